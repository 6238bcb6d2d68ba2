// Labelled HTML controls for a gabor-lab canvas (web/gabor-lab.js's `accessible` option). eframe
// on the web gives egui's widgets no accessibility tree (no AccessKit there), so a screen reader
// or a keyboard user meets only a canvas. Beside each canvas this puts a <form> with one labelled
// control per setting of the current mode (the app's `controls()` list): a slider (min, max,
// step, aria-valuetext) for a number, a <select> for a choice, a checkbox for a toggle. Changing
// one sets the app's value; the form follows the app's state (after each change and on a slow
// interval). The form is visually hidden until a control in it has keyboard focus (the skip-link
// pattern); then it shows over the canvas's top-left corner.

const REFRESH_MS = 1000;
const STYLE_ID = 'gabor-lab-controls-style';
const CSS = `
.gabor-lab-controls { position: absolute; z-index: 2; box-sizing: border-box; margin: 0;
  padding: 8px 12px; overflow: auto; background: #1b1b1b; color: #eee; border: 1px solid #777;
  border-radius: 4px; font: 14px/1.4 system-ui, sans-serif; text-align: left; }
.gabor-lab-controls:not(:focus-within) { width: 1px !important; height: 1px !important;
  padding: 0; border: 0; overflow: hidden; clip-path: inset(50%); white-space: nowrap; }
.gabor-lab-controls h2 { font-size: 14px; margin: 0 0 6px; }
.gabor-lab-controls .gabor-lab-control { display: flex; align-items: center; gap: 8px; margin: 4px 0; }
.gabor-lab-controls .gabor-lab-control > label { flex: 1 1 auto; }
.gabor-lab-controls input[type=range] { width: 10em; }
.gabor-lab-controls .gabor-lab-value { min-width: 5em; font-variant-numeric: tabular-nums; }
`;
let forms = 0;

function format(value) {
  if (typeof value !== 'number') return String(value);
  return Number.isInteger(value) ? String(value) : String(Number(value.toPrecision(4)));
}

// The app's bounds are f32s (0.004999999888241291): as typed (0.005).
const round = (x) => Number(x.toPrecision(7));

// A slider's bounds and step. Where the app allows any value (step 0), a round step about 1/200
// of the range, and the low end on that step's grid (the grid starts there), so that the slider's
// values are round too; a value past the app's bounds is sent as the bound.
function slider(c) {
  const [min, max] = [round(c.min), round(c.max)];
  if (c.step > 0) return { min, max, step: c.step, low: min };
  const step = 10 ** Math.floor(Math.log10((max - min) / 200));
  return { min, max, step, low: Number((Math.floor(min / step + 1e-9) * step).toPrecision(12)) };
}

// What a control's element depends on besides its value: a change rebuilds it.
const shape = (c) => JSON.stringify([c.name, c.kind, c.label, c.options, c.min, c.max, c.step]);

// The form's name: the figure's caption up to its first full stop ("Figure 1"), if any.
function formName(canvas) {
  const caption = canvas.closest('figure')?.querySelector('figcaption')?.textContent.trim();
  const figure = caption?.split(/\.\s/)[0];
  return figure && figure.length < 40 ? `Settings of ${figure}` : 'gabor-lab settings';
}

/**
 * Makes the form after `after` (an element beside the canvas). `lab`: { controls(), set(name,
 * value), on('change', f) }. Returns { form, refresh(), destroy() }.
 */
export function accessibleControls(canvas, lab, after = canvas) {
  if (!document.getElementById(STYLE_ID)) {
    const style = document.createElement('style');
    style.id = STYLE_ID;
    style.textContent = CSS;
    document.head.append(style);
  }
  const prefix = `gabor-lab-${++forms}`;
  const form = document.createElement('form');
  form.className = 'gabor-lab-controls';
  form.setAttribute('aria-label', formName(canvas));
  form.addEventListener('submit', (e) => e.preventDefault());
  const heading = document.createElement('h2');
  heading.textContent = form.getAttribute('aria-label');
  form.append(heading);
  after.insertAdjacentElement('afterend', form);
  // Shown over the canvas's top-left corner while it has focus.
  form.addEventListener('focusin', () => {
    Object.assign(form.style, {
      left: `${canvas.offsetLeft}px`, top: `${canvas.offsetTop}px`,
      maxWidth: `${Math.max(canvas.offsetWidth, 280)}px`, maxHeight: `${Math.max(canvas.offsetHeight, 200)}px`,
    });
  });

  const rows = new Map(); // name -> { shape, row, input, output, control }
  const set = (name, value) => {
    try {
      lab.set(name, value);
    } catch (e) {
      console.warn(`gabor-lab: ${e.message ?? e}`);
    }
    refresh();
  };

  const makeRow = (c) => {
    const id = `${prefix}-${c.name}`;
    const row = document.createElement('div');
    row.className = 'gabor-lab-control';
    const text = document.createElement('label');
    text.htmlFor = id;
    text.textContent = c.label;
    row.append(text);
    let input, output = null;
    if (c.kind === 'range') {
      const { min, max, step, low } = slider(c);
      input = document.createElement('input');
      input.type = 'range';
      input.min = String(low);
      input.max = String(max);
      input.step = String(step);
      // The value for the eye; a screen reader hears aria-valuetext.
      output = document.createElement('span');
      output.className = 'gabor-lab-value';
      output.setAttribute('aria-hidden', 'true');
      input.addEventListener('input', () => set(c.name, String(Math.min(max, Math.max(min, Number(input.value))))));
    } else if (c.kind === 'choice') {
      input = document.createElement('select');
      for (const option of c.options) input.add(new Option(option, option));
      input.addEventListener('change', () => set(c.name, input.value));
    } else {
      input = document.createElement('input');
      input.type = 'checkbox';
      input.addEventListener('change', () => set(c.name, String(input.checked)));
    }
    input.id = id;
    input.name = c.name;
    row.append(input);
    if (output) row.append(output);
    return { shape: shape(c), row, input, output };
  };

  const show = (entry, c) => {
    const { input, output } = entry;
    if (c.kind === 'range') {
      // The slider's own value is the nearest step; the app's exact value is said and shown.
      // A slider in use keeps its position unless the app's value is elsewhere.
      if (document.activeElement !== input || Math.abs(Number(input.value) - c.value) > Number(input.step)) {
        input.value = String(c.value);
      }
      const text = format(c.value);
      if (input.getAttribute('aria-valuetext') !== text) {
        input.setAttribute('aria-valuetext', text);
        output.textContent = text;
      }
    } else if (c.kind === 'choice') {
      const value = String(c.value);
      if (![...input.options].some(o => o.value === value)) input.add(new Option(value, value));
      if (input.value !== value) input.value = value;
    } else if (input.checked !== Boolean(c.value)) {
      input.checked = Boolean(c.value);
    }
  };

  function refresh() {
    let list;
    try {
      list = lab.controls();
    } catch {
      return; // a destroyed or restarting instance: the next refresh catches up
    }
    const names = new Set(list.map(c => c.name));
    for (const [name, entry] of rows) {
      if (!names.has(name)) { entry.row.remove(); rows.delete(name); }
    }
    let before = heading;
    for (const c of list) {
      let entry = rows.get(c.name);
      if (entry && entry.shape !== shape(c)) { entry.row.remove(); entry = null; }
      if (!entry) { entry = makeRow(c); rows.set(c.name, entry); }
      // Moved only when out of place (moving the focused control would take its focus away).
      if (before.nextElementSibling !== entry.row) before.insertAdjacentElement('afterend', entry.row);
      before = entry.row;
      show(entry, c);
    }
  }

  refresh();
  const off = lab.on('change', refresh);
  const timer = setInterval(refresh, REFRESH_MS);
  return {
    form,
    refresh,
    destroy: () => {
      off();
      clearInterval(timer);
      form.remove();
    },
  };
}
