// Keyboard shortcuts, one table for the handler, the help dialog (?) and
// the tests. Keys typed into a text box, select or checkbox stay theirs. On
// a focused button space would click it again (say, Reset after Reset was
// clicked): there it means play/pause.

export type ActionId =
  | 'togglePlay'
  | 'step'
  | 'reset'
  | 'toggleNozzle'
  | 'toggleDrain'
  | 'toggleView'
  | 'nextTool'
  | 'share'
  | 'help';

export interface Shortcut {
  /** KeyboardEvent.key values, the first as shown. */
  keys: readonly string[];
  /** How the help names the key. */
  shown: string;
  label: string;
  action: ActionId;
}

export const SHORTCUTS: readonly Shortcut[] = [
  { keys: [' '], shown: 'Space', label: 'Play / pause', action: 'togglePlay' },
  { keys: ['s', 'S'], shown: 'S', label: 'Step one frame (1/60 s)', action: 'step' },
  { keys: ['r', 'R'], shown: 'R', label: 'Reset: start the scene again', action: 'reset' },
  { keys: ['n', 'N'], shown: 'N', label: 'Nozzle on / off', action: 'toggleNozzle' },
  { keys: ['d', 'D'], shown: 'D', label: 'Drain open / closed', action: 'toggleDrain' },
  { keys: ['v', 'V'], shown: 'V', label: 'Show the liquid surface / the raw particles', action: 'toggleView' },
  { keys: ['t', 'T'], shown: 'T', label: 'Next click tool: burst, explosion, drop a body', action: 'nextTool' },
  { keys: ['l', 'L'], shown: 'L', label: 'Copy a link to this view', action: 'share' },
  { keys: ['?'], shown: '?', label: 'This list of shortcuts (Escape closes it)', action: 'help' },
];

/** What the pointer does, for the help beside the keys. */
export const POINTER_HELP: readonly { what: string; does: string }[] = [
  { what: 'Click or tap', does: 'the click tool: a burst of liquid, an explosion, or drop a body' },
  { what: 'Drag (mouse, pen or one finger)', does: 'push the liquid along the drag' },
  { what: 'Drag a body', does: 'move it; let go while moving to throw it' },
  { what: 'Two fingers', does: 'nothing: the view neither pans nor zooms, it always shows the whole container' },
];

export type Actions = Record<ActionId, () => void>;

interface KeyLike {
  key: string;
  ctrlKey: boolean;
  metaKey: boolean;
  altKey: boolean;
  target: EventTarget | null;
}

function typingInto(t: EventTarget | null): boolean {
  // `instanceof` on the page's classes; absent in Node (unit tests).
  if (typeof HTMLInputElement !== 'undefined' && t instanceof HTMLInputElement) return t.type !== 'range';
  return (
    (typeof HTMLSelectElement !== 'undefined' && t instanceof HTMLSelectElement) ||
    (typeof HTMLTextAreaElement !== 'undefined' && t instanceof HTMLTextAreaElement)
  );
}

/** The action a key press means, or null (a modifier held, typing, or no
 * shortcut). */
export function shortcutFor(e: KeyLike): ActionId | null {
  if (e.ctrlKey || e.metaKey || e.altKey || typingInto(e.target)) return null;
  return SHORTCUTS.find((s) => s.keys.includes(e.key))?.action ?? null;
}

export function attachKeyboard(target: Window, actions: Actions): void {
  target.addEventListener('keydown', (e) => {
    const a = shortcutFor(e);
    if (a === null) return;
    e.preventDefault();
    actions[a]();
  });
}

/** Fills the help dialog: the shortcuts, then what the pointer does. */
export function buildHelp(dialog: HTMLDialogElement): void {
  const h = document.createElement('h2');
  h.id = 'help-title';
  h.textContent = 'Keyboard and pointer';
  const keys = document.createElement('dl');
  for (const s of SHORTCUTS) {
    const dt = document.createElement('dt');
    const kbd = document.createElement('kbd');
    kbd.textContent = s.shown;
    dt.append(kbd);
    const dd = document.createElement('dd');
    dd.textContent = s.label;
    keys.append(dt, dd);
  }
  const pointer = document.createElement('dl');
  for (const p of POINTER_HELP) {
    const dt = document.createElement('dt');
    dt.textContent = p.what;
    const dd = document.createElement('dd');
    dd.textContent = p.does;
    pointer.append(dt, dd);
  }
  // For game developers: the engine in a game of their own.
  const embed = document.createElement('p');
  const link = document.createElement('a');
  link.href = 'examples/planck.html';
  link.textContent = 'rill water in a planck.js (Box2D) game';
  embed.append('Example: ', link, ', where planck moves the boxes and rill the water.');
  const close = document.createElement('button');
  close.type = 'button';
  close.textContent = 'Close';
  close.addEventListener('click', () => {
    dialog.close();
  });
  dialog.replaceChildren(h, keys, pointer, embed, close);
}
