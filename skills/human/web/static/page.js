// The pages of `adverbs label --web` and `adverbs teach --web`: plain script, no library, on top
// of phrase.js (the phrase field, the calls and the pictures every page shares). Every text that
// comes from the server (phrases, messages, names, file paths) is put into the page with
// textContent, never as markup.
"use strict";

(function () {
  const { $, put, caller, picture, showPair, answering, ANSWER_WORDS } = window.adverbsPhrase;
  const kind = document.body.dataset.page;
  const match = location.pathname.match(/^\/s\/([^/]+)/);
  const base = match ? `/s/${match[1]}/` : "/";
  const call = caller("the server cannot be reached; is it still running?");
  let state = null;

  const WORDS = {
    ...ANSWER_WORDS,
    good: kind === "teach" ? "Enter: it is right, the session ends" : "'good' ends a teaching session",
    quit: "Enter stops; you can go on later",
    help: "Enter shows the instructions again",
  };

  function poles() {
    return state.poles.map((pair) => pair.join(" / ")).join("; ");
  }

  function renderLabel() {
    put($("instructions"), `Say it with ${poles()}; "a little" and "much" ` +
      "set the degree. Enter saves the phrase; Same if you see no difference; Undo takes back " +
      "your last answer.");
    put($("progress"), `label ${state.label} of ${state.of}` + (state.who ? ` \u00b7 ${state.who}` : ""));
    showPair(state);
  }

  function renderExecution(prefix, view, title) {
    $(prefix).hidden = !view;
    if (!view) return;
    picture($(`${prefix}-picture`), view.picture);
    put($(`${prefix}-title`), `${title}: execution ${view.execution}`);
    put($(`${prefix}-summary`), view.summary || "");
  }

  function renderTeach() {
    put($("instructions"), state.instructions);
    const latest = state.latest ? state.latest.execution : 0;
    put($("progress"), `execution ${latest} \u00b7 ${state.corrections} correction(s)`);
    $("target").hidden = !state.target;
    put($("target"), state.target ? `target: ${state.target}` : "");
    renderExecution("latest", state.latest, "latest");
    renderExecution("previous", state.previous, "previous");
  }

  function render(next) {
    state = next;
    if (kind === "label") renderLabel(); else renderTeach();
    put($("message"), state.message);
    const finished = state.status !== "in progress";
    $("work").hidden = finished;
    $("done").hidden = !finished;
    if (finished) {
      put($("done-title"), state.status === "complete" || state.status === "good" ||
        state.status === "reached" ? "Finished" : "Stopped");
      put($("done-message"), state.message);
      put($("message"), "");
      $("done-title").focus();
    }
  }

  function startSession() {
    answering({
      call,
      address: (name) => base + name,
      render,
      open: (current) => current.status === "in progress",
      words: WORDS,
      empty: kind === "label" ? "Type a phrase, or press Same (Alt+S)." : "Type a phrase, or press Good (Alt+G).",
      stale: "That was answered in another window; here is what comes next.",
    }).start();
  }

  function startJoin() {
    $("join-form").addEventListener("submit", async (event) => {
      event.preventDefault();
      put($("join-error"), "");
      const { data } = await call("/join", { name: $("name").value.trim() });
      if (data.url) location.assign(data.url);
      else put($("join-error"), data.error || "the server did not answer");
    });
    $("name").focus();
  }

  if (kind === "join") startJoin(); else startSession();
})();
