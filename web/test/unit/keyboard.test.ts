import { describe, expect, it } from 'vitest';
import { SHORTCUTS, shortcutFor } from '../../src/ui/keyboard';
import type { ActionId } from '../../src/ui/keyboard';

const press = (key: string, mods: Partial<{ ctrlKey: boolean; metaKey: boolean; altKey: boolean }> = {}): ActionId | null =>
  shortcutFor({ key, ctrlKey: false, metaKey: false, altKey: false, target: null, ...mods });

describe('keyboard shortcuts (issue 18, item 7)', () => {
  it('maps each key to one action, in either case', () => {
    expect(press(' ')).toBe('togglePlay');
    expect(press('r')).toBe('reset');
    expect(press('R')).toBe('reset');
    expect(press('s')).toBe('step');
    expect(press('N')).toBe('toggleNozzle');
    expect(press('d')).toBe('toggleDrain');
    expect(press('v')).toBe('toggleView');
    expect(press('t')).toBe('nextTool');
    expect(press('l')).toBe('share');
    expect(press('?')).toBe('help');
    expect(press('x')).toBeNull();
    expect(press('Enter')).toBeNull();
  });

  it('leaves keys with a modifier to the browser (Ctrl+R reloads)', () => {
    expect(press('r', { ctrlKey: true })).toBeNull();
    expect(press('l', { metaKey: true })).toBeNull();
    expect(press('d', { altKey: true })).toBeNull();
  });

  it('has no key twice, and a help line for every action', () => {
    const keys = SHORTCUTS.flatMap((s) => s.keys);
    expect(new Set(keys).size).toBe(keys.length);
    const actions = SHORTCUTS.map((s) => s.action);
    expect(new Set(actions).size).toBe(actions.length);
    for (const s of SHORTCUTS) {
      expect(s.label.length, s.action).toBeGreaterThan(5);
      expect(s.keys[0]?.toUpperCase() === s.shown.toUpperCase() || s.keys[0] === ' ', s.action).toBe(true);
    }
  });
});
