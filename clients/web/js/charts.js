// A small SVG line chart for the dashboard (scores over generations), with no dependencies.

const NS = 'http://www.w3.org/2000/svg';
export const COLOURS = ['#1f5fbf', '#b5461b', '#1d6b3a', '#7a3fa0', '#8a6d00', '#0e7c86'];

function svg(tag, attributes = {}, text) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = text;
  return e;
}

/**
 * @param {{name: string, points: [number, number][], dashed?: boolean}[]} series
 * @param {{yMin: number, yMax: number, xLabel: string, title: string}} axes
 */
export function lineChart(series, axes) {
  const W = 520, H = 220, L = 36, R = 10, T = 12, B = 34;
  const chart = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart', role: 'img', 'aria-label': axes.title });
  chart.append(svg('title', {}, axes.title));
  const xs = series.flatMap((s) => s.points.map((p) => p[0]));
  const xMin = Math.min(0, ...xs), xMax = Math.max(1, ...xs);
  const x = (v) => L + ((v - xMin) / (xMax - xMin || 1)) * (W - L - R);
  const y = (v) => T + (1 - (v - axes.yMin) / (axes.yMax - axes.yMin || 1)) * (H - T - B);
  for (let v = axes.yMin; v <= axes.yMax; v += Math.max(1, Math.round((axes.yMax - axes.yMin) / 5))) {
    chart.append(svg('line', { x1: L, x2: W - R, y1: y(v), y2: y(v), stroke: '#dde0e5' }));
    chart.append(svg('text', { x: L - 6, y: y(v) + 4, 'text-anchor': 'end' }, v));
  }
  for (let v = xMin; v <= xMax; ++v)
    chart.append(svg('text', { x: x(v), y: H - B + 16, 'text-anchor': 'middle' }, v));
  chart.append(svg('text', { x: (L + W - R) / 2, y: H - 4, 'text-anchor': 'middle' }, axes.xLabel));
  series.forEach((s, i) => {
    const colour = COLOURS[i % COLOURS.length];
    if (s.points.length > 1)
      chart.append(svg('polyline', {
        points: s.points.map((p) => `${x(p[0])},${y(p[1])}`).join(' '),
        fill: 'none', stroke: colour, 'stroke-width': 2, 'stroke-dasharray': s.dashed ? '5 4' : 'none',
      }));
    for (const p of s.points)
      chart.append(svg('circle', { cx: x(p[0]), cy: y(p[1]), r: 3, fill: colour }));
  });
  return chart;
}
