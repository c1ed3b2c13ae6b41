// Keyboard shortcuts: space = play/pause, R = reset. Keys typed into a text
// box, select or checkbox stay theirs. On a focused button space would click
// it again (say, Reset after Reset was clicked): there it means play/pause.

export interface Keys {
  togglePlay(): void;
  reset(): void;
}

function typingInto(t: EventTarget | null): boolean {
  if (t instanceof HTMLInputElement) return t.type !== 'range';
  return t instanceof HTMLSelectElement || t instanceof HTMLTextAreaElement;
}

export function attachKeyboard(target: Window, keys: Keys): void {
  target.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || typingInto(e.target)) return;
    if (e.key === ' ') {
      e.preventDefault();
      keys.togglePlay();
    } else if (e.key === 'r' || e.key === 'R') {
      e.preventDefault();
      keys.reset();
    }
  });
}
