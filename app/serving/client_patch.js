/* idm2r's accessibility patch of viser 1.1.1's page (issue 26): what viser's components get wrong for a
   keyboard, a screen reader or low vision, and that no public API of viser reaches. Served inline as the
   page's first script, its SHA-256 in the page's Content-Security-Policy (app/serving/client_patch.py).
   Each fix names the defect of viser's client and, after "Upstream:", the change in viser that would let
   it go. It adds no English of its own: names come from the labels the server sent, or from the page's
   marker (<span hidden data-page-lang="fr" data-close="Fermer" ...>, client_patch.page_marker). */
(() => {
  "use strict";
  let ids = 0; // ids given to the labels that controls are pointed at

  // The newest marker the server sent in the GUI (a language switch), else the one served with the page.
  const marker = () => {
    const sent = document.querySelectorAll("#root [data-page-lang]");
    return sent.length ? sent[sent.length - 1] : document.querySelector("[data-page-lang]");
  };
  const idOf = (el) => el.id || (el.id = `idm-name-${++ids}`);
  const named = (el) =>
    (el.getAttribute("aria-label") || "").trim() !== "" ||
    el.hasAttribute("aria-labelledby") ||
    (el.labels && el.labels.length > 0) ||
    (el.getAttribute("title") || "").trim() !== "";

  // 1. The page's language, for a page that switches language without reloading: <html lang> follows the
  //    marker. (Upstream: a `lang` option of configure_theme, set on <html> by the client.)
  function language(m) {
    const lang = m && m.dataset.pageLang;
    if (lang && document.documentElement.lang !== lang) document.documentElement.lang = lang;
  }

  // 2. Controls of a labelled row without a name. viser's LabeledInput (components/common.tsx) writes
  //    <label for={uuid}>, but Slider.tsx gives that uuid to Mantine's root <div> (not labelable): its thumb
  //    (role=slider, aria-label "") is nameless, and so is the number box beside it, which has no id; the
  //    boxes of Vector2/3 after the first likewise. Each is named by its row's visible label (the server's
  //    text, in the page's language). (Upstream: Slider.tsx passes thumbLabel={label} to Mantine's Slider
  //    and aria-label={label} to its NumberInput, common.tsx's VectorInput an aria-label per box.)
  const CONTROLS = "input:not([type=hidden]), textarea, select, [role=slider]";
  function nameControls() {
    for (const el of document.querySelectorAll(CONTROLS)) {
      if (named(el)) continue;
      let row = el.parentElement;
      for (let depth = 0; row && depth < 8; depth++, row = row.parentElement) {
        const labels = row.querySelectorAll("label");
        if (labels.length === 1) el.setAttribute("aria-labelledby", idOf(labels[0]));
        if (labels.length > 0) break; // several: a folder of rows, not this control's own
      }
    }
  }

  // 3. viser's progress bar (components/ProgressBar.tsx) has no label at all: Mantine's role=progressbar
  //    is nameless. It is named by the button before it, the action whose progress it shows. (Upstream:
  //    a `label` argument of add_progress_bar, passed as Progress.Section's aria-label.)
  function nameProgressBars() {
    for (const bar of document.querySelectorAll("[role=progressbar]")) {
      if (named(bar)) continue;
      let before = null;
      for (const button of document.querySelectorAll("#root button")) {
        if (button.compareDocumentPosition(bar) & Node.DOCUMENT_POSITION_FOLLOWING) before = button;
        else break;
      }
      const label = before && before.querySelector(".mantine-Button-label");
      if (label) bar.setAttribute("aria-labelledby", idOf(label));
    }
  }

  // 4. Buttons that are an icon only, with the words from the marker: the notification's close button
  //    (MessageHandler.tsx's notifications.show(), no closeButtonProps), the control panel's settings
  //    toggle (ControlPanel.tsx: its name is a Tooltip's label, in the DOM only while hovered) and the
  //    share button. (Upstream: closeButtonProps={{"aria-label": ...}}; aria-label on both ActionIcons.)
  const ICON_BUTTONS = [
    [".mantine-Notification-closeButton", "close"],
    ["button:has(svg.tabler-icon-adjustments), button:has(svg.tabler-icon-arrow-back)", "settings"],
    ["button:has(svg.tabler-icon-share)", "share"],
  ];
  function nameIconButtons(m) {
    for (const [selector, key] of ICON_BUTTONS) {
      const name = m && m.dataset[key];
      if (!name) continue;
      for (const el of document.querySelectorAll(selector)) {
        if (!el.hasAttribute("aria-label") || el.dataset.idmNamed) {
          // again after a language switch; only when it changes (a name set is a mutation: another pass)
          if (el.getAttribute("aria-label") !== name) el.setAttribute("aria-label", name);
          el.dataset.idmNamed = "1";
        }
      }
    }
  }

  // 5. Scrolled regions a keyboard cannot reach: a panel (Mantine's ScrollArea viewport) or a wide
  //    equation whose content has nothing focusable cannot be scrolled without a mouse. Each becomes a
  //    tab stop (its arrow keys then scroll it, fix 6). Looked for at most every 300 ms: it reads the
  //    layout. (Upstream: viser's panels give their ScrollArea viewport tabIndex={0}.)
  const FOCUSABLE = "a[href], button, input, select, textarea, [tabindex]:not([tabindex='-1'])";
  function reachScrolled() {
    for (const el of document.querySelectorAll("#root div")) {
      if (el.scrollHeight <= el.clientHeight && el.scrollWidth <= el.clientWidth) continue; // as axe counts
      if (el.hasAttribute("tabindex") || el.querySelector(FOCUSABLE)) continue;
      const style = getComputedStyle(el);
      if (/auto|scroll/.test(style.overflowX + style.overflowY)) el.tabIndex = 0;
    }
  }

  // 10. viser's own words: the names and tooltips of its dock's controls (dock/handles.tsx, TabGroupFrame.tsx,
  //     MinimizedBar.tsx, VerticalMinimizedColumn.tsx), of a plot's expand button (UplotComponent.tsx)
  //     and its browser warnings (BrowserWarning.tsx) are English literals. Each is shown in the page's
  //     language, from the marker's data-viser (English -> this language, client_patch.VISER_WORDS). The
  //     English is kept beside what was set, so that a later switch finds it again, and a name React sets
  //     anew is translated anew. (Upstream: the client takes these strings from a `messages` option of
  //     configure_theme.)
  //     Elements whose words are their first text node: a tooltip, a notification's title and message.
  const TEXTED = ".mantine-Tooltip-tooltip, .mantine-Notification-title, .mantine-Notification-description";
  const WORDED = "button[aria-label], [role=button][aria-label], " + TEXTED;
  let wordsOf = null;
  let words = {};
  function viserWords(m) {
    const source = (m && m.dataset.viser) || "{}";
    if (source !== wordsOf) {
      wordsOf = source;
      try {
        words = JSON.parse(source);
      } catch (e) {
        words = {};
      }
    }
    for (const el of document.querySelectorAll(WORDED)) {
      const texted = el.matches(TEXTED);
      const text = texted ? el.firstChild : null; // its words: its first text node
      if (texted && !(text && text.nodeType === Node.TEXT_NODE)) continue;
      const shown = texted ? text.nodeValue : el.getAttribute("aria-label");
      const english = shown === el.dataset.idmShown ? el.dataset.idmEn : shown;
      const word = Object.prototype.hasOwnProperty.call(words, english) ? words[english] : null;
      if (word === null || word === shown) continue;
      if (texted) text.nodeValue = word;
      else el.setAttribute("aria-label", word);
      el.dataset.idmEn = english;
      el.dataset.idmShown = word;
    }
  }

  // 11. The 3D view in words (app/panels/arm/description.py, WCAG 1.1.1): viser's scene is a <canvas>
  //     without a role or a name (App.tsx's <Canvas>), so a screen reader gets nothing of it. The canvas
  //     gets role=img, its name the text of the server's [data-scene-description] (visually hidden, CSS
  //     below) and that element as its description. No live region: it would chatter while a slider
  //     moves. Each attribute is set only when it differs (a set is a mutation: another pass). (Upstream:
  //     a `description=` of the scene API, rendered as the Canvas's role="img" and aria-label.)
  const sceneCanvas = () => {
    const engine = document.querySelector("#root canvas[data-engine]"); // three.js's, as react-three-fiber marks it
    if (engine) return engine;
    for (const c of document.querySelectorAll("#root canvas")) if (!c.closest(".uplot")) return c;
    return null;
  };
  function describeScene() {
    const source = document.querySelector("#root [data-scene-description]");
    const canvas = source && sceneCanvas();
    if (!canvas) return;
    const text = source.textContent.trim();
    const id = idOf(source);
    if (canvas.getAttribute("role") !== "img") canvas.setAttribute("role", "img");
    if (text && canvas.getAttribute("aria-label") !== text) canvas.setAttribute("aria-label", text);
    if (canvas.getAttribute("aria-describedby") !== id) canvas.setAttribute("aria-describedby", id);
  }

  // 12. Charts (WCAG 1.1.1): a uPlot chart (UplotComponent.tsx) is canvases, nothing a screen reader
  //     reads. The server sends, right after each chart, a visually hidden [data-chart-description]
  //     (aria-hidden: read through the chart only): its title and its data in words (app/panels/charts.py).
  //     The chart's plot area (uPlot's .u-wrap; its title and legend stay text) becomes a role=img named
  //     by the title and described by the words. Set only when it differs: the observer sees attributes.
  //     (Upstream: a `description` option of add_uplot, an aria-label/aria-description on its container.)
  const setOnce = (el, key, value) => {
    if (el.getAttribute(key) !== value) el.setAttribute(key, value);
  };
  function describeCharts() {
    for (const d of document.querySelectorAll("#root [data-chart-description]")) {
      let el = d;
      while (el && !el.previousElementSibling && el.id !== "root") el = el.parentElement;
      const before = el && el.previousElementSibling; // the element just before the description's
      const plot = before && before.querySelector(".uplot-container .u-wrap");
      const name = d.querySelector("[data-chart-name]");
      const details = d.querySelector("[data-chart-details]");
      if (!plot || !name || !details) continue; // the chart is hidden, or not yet drawn
      setOnce(plot, "role", "img");
      setOnce(plot, "aria-labelledby", idOf(name));
      setOnce(plot, "aria-describedby", idOf(details));
    }
  }

  // While a pass is due, <html data-a11y-pending>: what the browser tests wait on before they read the page.
  let queued = false;
  let scanned = -Infinity;
  let scan = null;
  const pending = () => document.documentElement.toggleAttribute("data-a11y-pending", queued || scan !== null);
  function scrolled() {
    scan = null;
    scanned = performance.now();
    reachScrolled();
    pending();
  }
  // 8. The torques in words (app/panels/readouts/live.py): viser replaces an HTML element's content at each
  //    update, and a live region made anew is not reliably announced; so one persistent region, outside
  //    React's root, takes the text of the server's [data-live-source]. (Upstream: a `live=` option of
  //    add_html that keeps its container and gives it aria-live.)
  const region = document.createElement("div");
  region.setAttribute("role", "status");
  region.setAttribute("aria-live", "polite");
  region.setAttribute("data-live-region", "");
  region.style.cssText = "position:absolute;width:1px;height:1px;overflow:hidden;clip-path:inset(50%);white-space:nowrap";
  function live() {
    if (!region.isConnected && document.body) document.body.appendChild(region);
    const source = document.querySelector("#root [data-live-source]");
    const text = source ? source.textContent.trim() : "";
    if (text && region.textContent !== text) region.textContent = text;
  }

  // 9. Reduced motion (WCAG 2.3.3): the server learns the page's preference from localStorage
  //    ("idm2r-reduced-motion", app/panels/arm/camera.py: the control lab then shows a run still), the
  //    page's own transitions stop (CSS below), and so does the camera's glide: CameraControls.tsx gives
  //    drei's controls smoothTime={0.05}, with which the arrow keys' turns and the "Reset view" button
  //    (an animated setLookAt) ease in over a few frames; with 0 each step lands at once. (Upstream:
  //    viser's client passes prefers-reduced-motion to its camera controls' smoothTime and to the
  //    client's messages.)
  const reduce = matchMedia("(prefers-reduced-motion: reduce)");
  const SMOOTH_TIME = 0.05; // s, viser's
  function stillCamera() {
    const controls = window.__viserMutable && window.__viserMutable.cameraControl;
    const want = reduce.matches ? 0 : SMOOTH_TIME;
    if (controls && controls.smoothTime !== want) controls.smoothTime = want;
  }
  const remember = () => {
    try {
      localStorage.setItem("idm2r-reduced-motion", reduce.matches ? "1" : "0");
    } catch (e) {
      /* storage refused (a private window): the server then animates as by default */
    }
  };
  remember();
  reduce.addEventListener("change", () => {
    remember();
    queue();
  });

  function fix() {
    queued = false;
    const m = marker();
    language(m);
    live();
    nameControls();
    nameProgressBars();
    nameIconButtons(m);
    viserWords(m);
    stillCamera();
    describeScene();
    describeCharts();
    const wait = scanned + 300 - performance.now();
    if (wait <= 0) scrolled();
    else scan = scan || setTimeout(scrolled, wait); // and once more after the last change
    pending();
  }
  const queue = () => {
    if (!queued) requestAnimationFrame(fix); // once a frame at most, however many nodes React inserted
    queued = true;
    pending();
  };
  // A font that arrives (the math font, first used when a lesson opens) widens what it draws: no mutation.
  document.fonts.addEventListener("loadingdone", queue);
  window.addEventListener("resize", queue);
  new MutationObserver(queue).observe(document.documentElement, {
    subtree: true,
    childList: true,
    attributes: true,
    attributeFilter: ["aria-selected", "hidden", "data-page-lang", "aria-label"], // a tab opened, a marker
    // changed, a name React set anew
  });

  // 6. Keys typed into a control stay in it. viser's CameraControls.tsx listens for the arrow keys on
  //    document and skips only INPUT/TEXTAREA/SELECT/contentEditable targets: the arrows of Mantine's
  //    slider (a <div role=slider>), of a tab list or of a scrolled panel also turned the camera. This
  //    listener, on <html> in the bubble phase, runs after React's (on #root) and before the camera's.
  //    (Upstream: CameraControls.tsx ignores a keydown whose target is neither the body nor the canvas.)
  const KEYS = new Set(["ArrowUp", "ArrowDown", "ArrowLeft", "ArrowRight", "PageUp", "PageDown", "Home", "End"]);
  document.documentElement.addEventListener("keydown", (event) => {
    const t = event.target;
    if (KEYS.has(event.key) && t instanceof Element && t !== document.body && t.tagName !== "CANVAS") {
      event.stopPropagation();
    }
  });

  // 7. Styles (light scheme: the app's; dark keeps Mantine's, which pass).
  const style = document.createElement("style");
  style.textContent = `
/* Focus always visible (WCAG 2.4.7): viser's dock tabs, panel buttons and scrolled regions draw none. */
:focus-visible { outline: 2px solid #1864ab !important; outline-offset: 1px !important; }
[data-mantine-color-scheme="dark"] :focus-visible { outline-color: #74c0fc !important; }
/* Contrast (1.4.3): viser's labels are Mantine's "dimmed" grey (3.3:1 on white) and a gray button's
   white text sits on gray-6 (3.3:1). (Upstream: LabeledInput's c="dimmed" -> a 4.5:1 grey.) */
:root[data-mantine-color-scheme="light"] {
  --mantine-color-dimmed: var(--mantine-color-gray-7) !important;
  --mantine-color-gray-filled: var(--mantine-color-gray-7) !important;
  --mantine-color-gray-filled-hover: var(--mantine-color-gray-8) !important;
}
/* Targets of 24 x 24 px at least (2.5.8): the slider's thumb (0.5 x 0.75 rem) grows by a transparent
   border, so it looks the same; checkboxes and the panels' minimise handle grow. (Upstream: Slider.tsx's
   thumb styles; Checkbox size; the dock's handle width.) */
.mantine-Slider-thumb { border: solid transparent !important; border-width: 7px 9px !important;
  background-clip: padding-box !important; box-sizing: content-box !important; }
.mantine-Checkbox-input, .mantine-Checkbox-inner { min-width: 24px; min-height: 24px; }
[data-dock-minimize] { min-width: 24px; }
/* Fix 11: the scene's description is read through the canvas, not shown (visually hidden, still in the
   accessibility tree: not display:none). */
[data-scene-description] { position: absolute !important; width: 1px; height: 1px; overflow: hidden;
  clip-path: inset(50%); white-space: nowrap; }
/* Fix 12: a chart's words, for a screen reader only (display:none would hide them from it too). */
.idm-visually-hidden { position: absolute !important; width: 1px !important; height: 1px !important;
  overflow: hidden !important; clip-path: inset(50%) !important; white-space: nowrap !important; }
/* Reduced motion (2.3.3): no transition or animation of the page's own elements. */
@media (prefers-reduced-motion: reduce) {
  *, *::before, *::after { transition-duration: 0s !important; animation-duration: 0s !important;
    scroll-behavior: auto !important; }
}
`;
  document.head.appendChild(style);
})();
