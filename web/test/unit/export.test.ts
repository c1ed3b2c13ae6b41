import { describe, expect, it } from 'vitest';
import { MAX_ROWS, SeriesLog, stamp } from '../../src/ui/export';
import type { SeriesRow } from '../../src/ui/export';

const row = (time: number, more: Partial<SeriesRow> = {}): SeriesRow => ({
  time,
  particles: 100,
  levelMm: 12.5,
  volumeL: 0.75,
  inflowLs: 0.05,
  outflowLs: 0,
  probePa: 120.25,
  maxSpeed: 1.5,
  ...more,
});

describe('SeriesLog', () => {
  it('writes a header with units and one line per row, empty cells for missing readings', () => {
    const log = new SeriesLog();
    log.add(row(0.1));
    log.add(row(0.2, { levelMm: null, probePa: null }));
    expect(log.toCsv()).toBe(
      'time_s,particles,fill_level_mm,volume_l,inflow_l_per_s,outflow_l_per_s,probe_pressure_pa,max_speed_m_per_s\n' +
        '0.1,100,12.5,0.75,0.05,0,120.25,1.5\n' +
        '0.2,100,,0.75,0.05,0,,1.5\n',
    );
  });

  it('ignores a repeated time and starts over when time goes back (a reset)', () => {
    const log = new SeriesLog();
    log.add(row(0.1));
    log.add(row(0.2));
    log.add(row(0.2, { particles: 7 }));
    expect(log.length).toBe(2);
    log.add(row(0.05));
    expect(log.length).toBe(1);
    expect(log.toCsv().split('\n')[1]).toBe('0.05,100,12.5,0.75,0.05,0,120.25,1.5');
  });

  it('keeps at most MAX_ROWS, dropping the oldest', () => {
    const log = new SeriesLog();
    for (let k = 0; k < MAX_ROWS + 10; k++) log.add(row(k * 0.1));
    expect(log.length).toBe(MAX_ROWS);
    expect(log.toCsv().split('\n')[1]?.startsWith(String(10 * 0.1))).toBe(true);
  });

  it('writes no NaN or infinity', () => {
    const log = new SeriesLog();
    log.add(row(0.1, { maxSpeed: Number.NaN, inflowLs: Number.POSITIVE_INFINITY }));
    expect(log.toCsv().split('\n')[1]).toBe('0.1,100,12.5,0.75,,0,120.25,');
  });
});

describe('stamp', () => {
  it('names a file by the simulated time', () => {
    expect(stamp(12.345)).toBe('t12.3s');
  });
});
