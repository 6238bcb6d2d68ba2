// Cooperative gestures for a canvas embedded in a page (web/gabor-lab.js's `gestures` option),
// the way embedded maps do it: an inactive figure lets the wheel and one-finger drags scroll the
// page; a click or tap on it (or keyboard focus) makes it active, and it takes every gesture
// until the user clicks or taps elsewhere, presses Escape, or it loses focus. Ctrl+wheel (a
// trackpad's pinch too) and a two-finger pinch always go to the figure.
//
// How: eframe listens on the canvas (wheel, pointerdown, touchstart) and on the document
// (touchmove, touchend, pointerup) and calls preventDefault there. Capture-phase listeners on the
// window, which run before any of them, stop the propagation (never the default action) of the
// events aimed at an inactive canvas, so eframe never sees them and the browser scrolls the page.

const HINT_MS = 1500;
const WHEEL_HINT = 'Click the figure to zoom and drag · or hold Ctrl and scroll';
const TOUCH_HINT = 'Tap the figure to zoom and drag · or pinch it';

/** True when the canvas covers the whole viewport (a full-page app rather than an embed). */
function coversViewport(canvas) {
  const r = canvas.getBoundingClientRect();
  return r.left <= 1 && r.top <= 1 && r.right >= window.innerWidth - 1 && r.bottom >= window.innerHeight - 1;
}

/**
 * Gates the canvas's gestures. `mode`: 'always' | 'activate' | undefined (undefined: 'activate'
 * unless the canvas covers the viewport, decided again on each resize). `textAgent`: eframe's
 * hidden text input beside the canvas (focus moving there keeps the figure active).
 * Returns { active(), mode(), setTextAgent(element), releaseFocus(), destroy() }.
 */
export function gateGestures(canvas, { mode, textAgent: agent = null } = {}) {
  let textAgent = agent;
  if (mode !== undefined && mode !== 'always' && mode !== 'activate') {
    throw new Error(`gabor-lab: gestures: '${mode}' is not 'always' or 'activate'`);
  }
  const resolve = () => mode ?? (coversViewport(canvas) ? 'always' : 'activate');
  let resolved = resolve();
  let active = false;
  let pinching = false; // a two-finger gesture that began on the inactive canvas goes through
  const blockedPointers = new Set(); // touch pointers whose press the figure did not see
  const original = { touchAction: canvas.style.touchAction, outline: canvas.style.outline,
    outlineOffset: canvas.style.outlineOffset };
  let hint = null;
  let hintTimer = 0;
  // What the user did last, 'key' or 'pointer': eframe itself moves the focus to the canvas (from
  // its text agent, each frame while the app has focus, the page's first figure included), so
  // only a focus that follows a key press (Tab) is the keyboard's.
  let lastInput = null;

  const gated = () => resolved === 'activate' && !active;
  const style = () => {
    if (resolved === 'always') {
      Object.assign(canvas.style, original);
      return;
    }
    // pan-y without pinch-zoom: a one-finger swipe scrolls the page, a pinch on the figure is
    // the figure's (the browser would otherwise zoom the page at the same time).
    canvas.style.touchAction = active ? 'none' : 'pan-y';
    canvas.style.outline = active ? '2px solid rgba(110, 160, 255, 0.85)' : original.outline;
    canvas.style.outlineOffset = active ? '-2px' : original.outlineOffset;
    canvas.dataset.gaborLabActive = String(active);
  };
  const setActive = (value) => {
    if (active === value) return;
    active = value;
    if (active) hideHint();
    style();
  };

  const hideHint = () => {
    clearTimeout(hintTimer);
    hint?.remove();
    hint = null;
  };
  const showHint = (text) => {
    if (!hint) {
      hint = document.createElement('div');
      hint.className = 'gabor-lab-hint';
      hint.setAttribute('aria-hidden', 'true');
      Object.assign(hint.style, {
        position: 'absolute', boxSizing: 'border-box', display: 'flex', alignItems: 'center',
        justifyContent: 'center', padding: '16px', pointerEvents: 'none', zIndex: '1',
        background: 'rgba(0, 0, 0, 0.5)', color: '#fff', font: '15px/1.4 system-ui, sans-serif',
        textAlign: 'center', borderRadius: getComputedStyle(canvas).borderRadius,
      });
      canvas.insertAdjacentElement('afterend', hint);
    }
    // Placed like eframe's text agent: a sibling, so its containing block is the canvas's
    // offsetParent's.
    Object.assign(hint.style, {
      left: `${canvas.offsetLeft}px`, top: `${canvas.offsetTop}px`,
      width: `${canvas.offsetWidth}px`, height: `${canvas.offsetHeight}px`,
    });
    hint.textContent = text;
    clearTimeout(hintTimer);
    hintTimer = setTimeout(hideHint, HINT_MS);
  };

  const onCanvas = (e) => e.target === canvas;
  const listeners = {
    wheel: (e) => {
      if (!onCanvas(e) || !gated() || e.ctrlKey) return;
      e.stopPropagation();
      showHint(WHEEL_HINT);
    },
    pointerdown: (e) => {
      lastInput = 'pointer';
      if (!onCanvas(e)) {
        // A press anywhere else gives the gestures back to the page.
        setActive(false);
        return;
      }
      if (!gated()) return;
      if (e.pointerType === 'touch') {
        // A touch becomes a tap (the click that activates) or a scroll of the page.
        blockedPointers.add(e.pointerId);
        e.stopPropagation();
      } else {
        // A mouse or pen press is the activating click, and goes through.
        setActive(true);
      }
    },
    pointerup: (e) => {
      if (blockedPointers.delete(e.pointerId)) e.stopPropagation();
    },
    pointercancel: (e) => {
      if (blockedPointers.delete(e.pointerId)) e.stopPropagation();
    },
    click: (e) => {
      if (onCanvas(e) && gated()) setActive(true);
    },
    touchstart: (e) => {
      if (!onCanvas(e) || !gated()) return;
      if (pinching) return;
      if (e.touches.length < 2) {
        e.stopPropagation();
        return;
      }
      // A second finger: a pinch, the figure's. The first finger's start was kept from eframe,
      // so it is told now (egui pinches only between touches it saw start).
      pinching = true;
      const changed = new Set([...e.changedTouches].map(t => t.identifier));
      const earlier = [...e.touches].filter(t => !changed.has(t.identifier));
      if (earlier.length) {
        try {
          canvas.dispatchEvent(new TouchEvent('touchstart', { bubbles: true, cancelable: true,
            touches: earlier, targetTouches: earlier, changedTouches: earlier }));
        } catch { /* no TouchEvent constructor: the pinch starts with the second finger only */ }
      }
    },
    touchmove: (e) => {
      if (!onCanvas(e) || !gated()) return;
      if (e.touches.length >= 2) pinching = true;
      if (pinching) return;
      e.stopPropagation();
      showHint(TOUCH_HINT);
    },
    touchend: (e) => {
      if (!onCanvas(e) || !gated()) return;
      if (!pinching) e.stopPropagation();
      else if (e.touches.length === 0) pinching = false;
    },
    touchcancel: (e) => listeners.touchend(e),
    keydown: (e) => {
      lastInput = 'key';
      if (e.key === 'Escape') setActive(false);
    },
  };
  for (const [name, f] of Object.entries(listeners)) {
    window.addEventListener(name, f, { capture: true, passive: true });
  }
  // Keyboard focus activates; focus leaving the figure (not to its text agent, nor out of the
  // window, as a file chooser takes it) deactivates.
  const onFocus = () => { if (lastInput === 'key') setActive(true); };
  const onBlur = () => {
    setTimeout(() => {
      const now = document.activeElement;
      if (now === canvas || (textAgent && now === textAgent) || !document.hasFocus()) return;
      setActive(false);
    }, 0);
  };
  canvas.addEventListener('focus', onFocus);
  canvas.addEventListener('blur', onBlur);
  const onResize = () => {
    const next = resolve();
    if (next !== resolved) {
      resolved = next;
      if (resolved === 'always') active = false;
      style();
    }
  };
  window.addEventListener('resize', onResize);
  style();

  return {
    active: () => resolved === 'always' || active,
    mode: () => resolved,
    setTextAgent: (element) => { textAgent = element; },
    // eframe focuses each instance as it starts (its text agent, then the canvas), so the last
    // figure started would take the page's keys (Space, the arrows: no scrolling by keyboard).
    // An inactive embed gives that focus back; a click, a tap or Tab brings it.
    releaseFocus: () => {
      const now = document.activeElement;
      if (!gated() || !(now === canvas || (textAgent && now === textAgent))) return;
      now.blur();
      // The first Tab would go on from where that focus was (the last figure); from the page's
      // start instead, as on a page with nothing focused.
      const start = document.createElement('span');
      start.tabIndex = -1;
      document.body.prepend(start);
      start.focus({ preventScroll: true });
      start.remove();
    },
    destroy: () => {
      for (const [name, f] of Object.entries(listeners)) window.removeEventListener(name, f, { capture: true });
      canvas.removeEventListener('focus', onFocus);
      canvas.removeEventListener('blur', onBlur);
      window.removeEventListener('resize', onResize);
      hideHint();
      Object.assign(canvas.style, original);
      delete canvas.dataset.gaborLabActive;
    },
  };
}
