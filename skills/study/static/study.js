// The pages of `adverbs study serve`: plain script, no library, on top of phrase.js (the phrase
// field, the calls and the pictures it shares with the pages of `adverbs label --web`). Every
// text that comes from the server (phrases, messages, the study's texts) is put into the page
// with textContent, never as markup. Addresses are relative, so the study works behind a proxy
// under any path.
"use strict";

(function () {
  const { $, put, caller, picture, showPair, answering, ANSWER_WORDS } = window.adverbsPhrase;
  const call = caller("the study's server cannot be reached; try again in a moment");
  let state = null;
  let countdown = null;

  // A text of the study file as paragraphs (blank lines part them).
  function paragraphs(element, text) {
    element.replaceChildren();
    for (const part of String(text || "").split(/\n\s*\n/)) {
      if (!part.trim()) continue;
      const p = document.createElement("p");
      p.textContent = part.trim();
      element.append(p);
    }
  }

  function showOnly(screen) {
    for (const id of ["consent", "work", "done"]) $(id).hidden = id !== screen;
  }

  function renderWork() {
    const poles = state.poles.map((pair) => pair.join(" / ")).join("; ");
    put($("instructions"), `${state.question} Say it with ${poles}; "a little" and "much" set ` +
      "the degree. Enter saves; Same if you see no difference; Undo takes back your last answer.");
    const practice = state.screen === "practice";
    $("practice-note").hidden = !practice;
    if (practice) {
      put($("practice-note"), `Practice ${state.practice.number} of ${state.practice.of}: ` +
        "these answers are not part of the study.");
      put($("progress"), "practice");
    } else {
      const next = Math.min(state.progress.answered + 1, state.progress.of);
      put($("progress"), `pair ${next} of ${state.progress.of}`);
    }
    showPair(state);
  }

  function renderDone() {
    const done = state.done;
    put($("progress"), "finished");
    put($("done-thanks"), done.thanks);
    put($("done-code"), done.code);
    $("done-redirect").hidden = !done.redirect;
    if (done.redirect) {
      $("done-link").setAttribute("href", done.redirect);
      let left = Math.max(0, Math.round(done.after));
      const tick = () => {
        put($("done-countdown"), left > 0 ? `(you are taken there in ${left} s)` : "");
        if (left <= 0) {
          clearInterval(countdown);
          location.assign(done.redirect);
        }
        left -= 1;
      };
      if (countdown === null) {
        countdown = setInterval(tick, 1000);
        tick();
      }
    }
    $("mturk-form").hidden = !done.mturk;
    if (done.mturk) {
      $("mturk-form").setAttribute("action", done.mturk.action);
      $("mturk-assignment").value = done.mturk.assignmentId;
      $("mturk-code").value = done.code;
    }
    $("done-title").focus();
  }

  function render(next) {
    const before = state ? state.screen : null;
    state = next;
    put($("title"), state.title);
    put($("message"), state.message);
    if (state.screen === "consent") {
      showOnly("consent");
      paragraphs($("consent-text"), state.consent);
      paragraphs($("consent-instructions"), state.instructions);
      put($("progress"), "");
      if (before !== "consent") $("consent-title").focus();
    } else if (state.screen === "declined") {
      showOnly(null);
      put($("progress"), "");
    } else if (state.screen === "done") {
      showOnly("done");
      put($("message"), "");
      renderDone();
    } else {
      showOnly("work");
      renderWork();
    }
  }

  function startStudy() {
    const page = answering({
      call,
      address: (name) => name,
      render,
      open: () => true,
      words: ANSWER_WORDS,
      empty: "Type a phrase, or press Same (Alt+S).",
    });
    $("agree").addEventListener("click", () => page.send("consent", { agree: true }));
    $("decline").addEventListener("click", () => page.send("consent", { agree: false }));
    page.start();
  }

  async function startEntry() {
    const query = {};
    for (const [name, value] of new URLSearchParams(location.search)) query[name] = value;
    const { data } = await call("join", { query });
    $("joining").hidden = true;
    if (data.url) {
      location.replace(data.url);
    } else if (data.preview) {
      const preview = data.state;
      put($("title"), preview.title);
      paragraphs($("preview-consent"), preview.consent);
      paragraphs($("preview-instructions"), preview.instructions);
      picture($("preview-picture"), preview.picture);
      $("preview").hidden = false;
    } else {
      put($("entry-error"), data.error || "the study's server did not answer");
      $("entry-error").hidden = false;
    }
  }

  if (document.body.dataset.page === "entry") startEntry(); else startStudy();
})();
