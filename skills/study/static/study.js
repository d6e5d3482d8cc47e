// The pages of `adverbs study serve`: plain script, no library. Every text that comes from the
// server (phrases, messages, the study's texts) is put into the page with textContent, never as
// markup. Addresses are relative, so the study works behind a proxy under any path.
"use strict";

(function () {
  const $ = (id) => document.getElementById(id);
  let state = null;
  let busy = false;
  let checks = 0; // the number of the latest check sent; older answers are dropped
  let countdown = null;

  async function call(path, body) {
    const options = body === undefined ? {} : {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body),
    };
    let response;
    try {
      response = await fetch(path, options);
    } catch (error) {
      return { ok: false, status: 0, data: { error: "the study's server cannot be reached; try again in a moment" } };
    }
    const data = await response.json().catch(() => ({ error: `the server answered ${response.status}` }));
    return { ok: response.ok, status: response.status, data };
  }

  function put(element, text) {
    element.textContent = text === null || text === undefined ? "" : String(text);
  }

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

  const WORDY = /[\p{L}\p{N}'\u2019-]/u;
  function marked(element, text, column) {
    element.replaceChildren();
    const start = Math.max(0, Math.min((column || 1) - 1, text.length));
    let end = Math.min(start + 1, text.length);
    if (WORDY.test(text[start] || "")) {
      while (end < text.length && WORDY.test(text[end])) end += 1;
    }
    const mark = document.createElement("mark");
    mark.textContent = end > start ? text.slice(start, end) : "\u2423";
    element.append(document.createTextNode(text.slice(0, start)), mark,
                   document.createTextNode(text.slice(end)));
  }

  function showError(text, error) {
    put($("error-message"), error.message);
    marked($("error-echo"), text, error.column);
    put($("error-column"), error.column ? `column ${error.column}` : "");
    $("error").hidden = false;
    put($("reading"), "");
  }

  function clearCheck() {
    $("error").hidden = true;
    put($("reading"), "");
  }

  async function check() {
    const text = $("phrase").value;
    const number = ++checks;
    if (!text.trim()) {
      clearCheck();
      return;
    }
    const { data } = await call("check", { text });
    if (number !== checks || data.error) return;
    clearCheck();
    if (data.kind === "phrase") put($("reading"), `reads as: ${data.reading}`);
    else if (data.kind === "rejected") showError(text, data);
    else if (data.kind === "same") put($("reading"), "Enter saves: no difference worth a word");
    else if (data.kind === "undo") put($("reading"), "Enter takes back your last answer");
  }

  let timer = null;
  function checkSoon() {
    clearTimeout(timer);
    timer = setTimeout(check, 150);
  }

  function picture(element, address) {
    if (!address) {
      element.removeAttribute("src");
      element.hidden = true;
    } else if (element.getAttribute("src") !== address) {
      element.hidden = false;
      element.src = address;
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
    picture($("picture"), state.picture);
    $("summaries").hidden = !state.summaries;
    if (state.summaries) {
      put($("summary-first"), state.summaries[0]);
      put($("summary-second"), state.summaries[1]);
    }
    $("undo").disabled = !state.can_undo;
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

  async function send(name, body) {
    if (busy || !state) return;
    busy = true;
    document.body.setAttribute("aria-busy", "true");
    const text = body.text || "";
    const { ok, status, data } = await call(name, { ...body, shown: state.shown });
    busy = false;
    document.body.removeAttribute("aria-busy");
    if (data.state) render(data.state);
    const result = data.result || {};
    const field = $("phrase");
    if (result.kind === "rejected") {
      showError(text, result);
      field.focus();
      const at = Math.max(0, (result.column || 1) - 1);
      field.setSelectionRange(at, at);
      return;
    }
    if (!ok) put($("message"), data.error || `the server answered ${status}`);
    if (result.kind !== "empty" && result.kind !== "help") field.value = "";
    clearCheck();
    if (result.kind === "empty") put($("reading"), "Type a phrase, or press Same (Alt+S).");
    if (state.screen === "pair" || state.screen === "practice") field.focus();
  }

  async function startStudy() {
    const { data } = await call("state");
    if (data.error) {
      put($("message"), data.error);
      return;
    }
    render(data);
    $("agree").addEventListener("click", () => send("consent", { agree: true }));
    $("decline").addEventListener("click", () => send("consent", { agree: false }));
    $("phrase").addEventListener("input", checkSoon);
    $("phrase-form").addEventListener("submit", (event) => {
      event.preventDefault();
      clearTimeout(timer);
      send("answer", { text: $("phrase").value });
    });
    const buttons = Array.from(document.querySelectorAll("button[data-call]"));
    for (const button of buttons) {
      button.addEventListener("click", () => send(button.dataset.call, {}));
    }
    document.addEventListener("keydown", (event) => {
      if (!event.altKey || event.ctrlKey || event.metaKey || $("work").hidden) return;
      // event.code, not event.key: Alt+S is "ß" on some keyboards, but always the S key.
      const button = buttons.find((b) => `Key${b.dataset.shortcut.toUpperCase()}` === event.code);
      if (button && !button.disabled) {
        event.preventDefault();
        send(button.dataset.call, {});
      }
    });
    if (state.screen === "pair" || state.screen === "practice") $("phrase").focus();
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
