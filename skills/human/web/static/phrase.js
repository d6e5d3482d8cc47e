// What the pages of `adverbs label --web`, `adverbs teach --web` and `adverbs study serve` share:
// their calls, the phrase read by the grammar as it is typed (where it stops marked), the
// answers sent with Enter, the buttons and their Alt shortcuts, and the pictures. Plain script,
// no library; every text that comes from the server is put into the page with textContent,
// never as markup. A page's own script (page.js, study.js) loads after this one and uses
// `window.adverbsPhrase`.
"use strict";

window.adverbsPhrase = (function () {
  const $ = (id) => document.getElementById(id);
  const CHECK_DELAY = 120; // ms after the last key before the phrase is read
  // What Enter does with the words every page takes besides a phrase, said as they are typed.
  const ANSWER_WORDS = Object.freeze({
    same: "Enter saves: no difference worth a word",
    undo: "Enter takes back your last answer",
  });

  function put(element, text) {
    element.textContent = text === null || text === undefined ? "" : String(text);
  }

  // A function that calls the server: `call(path)` a GET, `call(path, body)` a JSON POST, each
  // giving `{ok, status, data}`; `unreachable` is the error when the server cannot be reached.
  function caller(unreachable) {
    return async function call(path, body) {
      const options = body === undefined ? {} : {
        method: "POST",
        headers: { "Content-Type": "application/json" },
        body: JSON.stringify(body),
      };
      let response;
      try {
        response = await fetch(path, options);
      } catch (error) {
        return { ok: false, status: 0, data: { error: unreachable } };
      }
      const data = await response.json().catch(() => ({ error: `the server answered ${response.status}` }));
      return { ok: response.ok, status: response.status, data };
    };
  }

  // The phrase with the word (or the sign) at `column` (1-based) marked: where the grammar
  // stopped. Past the last character, a mark stands for the word that is missing.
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

  // A picture at `address`, hidden without one; the same address is not fetched again.
  function picture(element, address) {
    if (!address) {
      element.removeAttribute("src");
      element.hidden = true;
    } else if (element.getAttribute("src") !== address) {
      element.hidden = false;
      element.src = address;
    }
  }

  // The pair being labelled: its picture, its summaries in numbers (if the state has them) and
  // whether Undo has an answer to take back.
  function showPair(state) {
    picture($("picture"), state.picture);
    $("summaries").hidden = !state.summaries;
    if (state.summaries) {
      put($("summary-first"), state.summaries[0]);
      put($("summary-second"), state.summaries[1]);
    }
    $("undo").disabled = !state.can_undo;
  }

  // The answering side of a page (#phrase in #phrase-form, #reading, #error, #message, #work,
  // buttons with data-call and data-shortcut). `options`:
  //   call: from caller(); address(name): the address of the page's call `name`;
  //   render(state): show a state the server sent; open(state): whether it takes answers;
  //   words: what Enter does with a word that is no phrase ("same", ...), shown as it is typed;
  //   empty: what an empty answer is told; stale: the message when the page answered was not
  //   the latest (409 "stale"), else the server's own.
  // `start()` shows the first state and listens; `send(name, body)` sends a call of the page.
  function answering(options) {
    const { call, address, render, open, words, empty, stale } = options;
    let state = null;
    let busy = false;
    let checks = 0; // the number of the latest check sent; older answers are dropped
    let timer = null;
    const show = (next) => {
      state = next;
      render(next);
    };
    const working = () => !$("work").hidden;

    async function check() {
      const text = $("phrase").value;
      const number = ++checks;
      if (!text.trim()) {
        clearCheck();
        return;
      }
      const { data } = await call(address("check"), { text });
      if (number !== checks || data.error) return;
      clearCheck();
      if (data.kind === "phrase") put($("reading"), `reads as: ${data.reading}`);
      else if (data.kind === "rejected") showError(text, data);
      else if (Object.hasOwn(words, data.kind)) put($("reading"), words[data.kind]);
    }

    function checkSoon() {
      clearTimeout(timer);
      timer = setTimeout(check, CHECK_DELAY);
    }

    async function send(name, body) {
      if (busy || !state || !open(state)) return;
      busy = true;
      document.body.setAttribute("aria-busy", "true");
      const text = body.text || "";
      const { ok, status, data } = await call(address(name), { ...body, shown: state.shown });
      busy = false;
      document.body.removeAttribute("aria-busy");
      if (data.state) show(data.state);
      const result = data.result || {};
      const field = $("phrase");
      if (result.kind === "rejected") {
        showError(text, result);
        field.focus();
        const at = Math.max(0, (result.column || 1) - 1);
        field.setSelectionRange(at, at);
        return;
      }
      if (!ok) {
        put($("message"), status === 409 && result.kind === "stale" && stale
          ? stale
          : data.error || `the server answered ${status}`);
      }
      if (result.kind !== "empty" && result.kind !== "help") field.value = "";
      clearCheck();
      if (result.kind === "empty") put($("reading"), empty);
      if (working()) field.focus();
    }

    async function start() {
      const { data } = await call(address("state"));
      if (data.error) {
        put($("message"), data.error);
        return;
      }
      show(data);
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
        if (!event.altKey || event.ctrlKey || event.metaKey || !working()) return;
        // event.code, not event.key: Alt+S is "ß" on some keyboards, but always the S key.
        const button = buttons.find((b) => `Key${b.dataset.shortcut.toUpperCase()}` === event.code);
        if (button && !button.disabled) {
          event.preventDefault();
          send(button.dataset.call, {});
        }
      });
      if (working()) $("phrase").focus();
    }

    return { start, send };
  }

  return Object.freeze({ $, put, caller, picture, showPair, answering, ANSWER_WORDS });
})();
