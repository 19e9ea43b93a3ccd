// The dashboard's panel-agreement table: Krippendorff's alpha (interval and ordinal) and
// ICC(2,k) per criterion, per generation and for the whole session, each read against its usual
// bands; a value that says nothing about the panel is shown as such, not as a number.

import { h } from './dom.js';

// Below this many candidates scored by every evaluator, an ICC rests on too little to mean anything.
const kMinIccCandidates = 5;

const undefinedCell = () =>
  h('td', { title: 'undefined until two evaluators have scored the same candidates' }, '—');

// Krippendorff (2004): 0.800 or more reliable, from 0.667 tentative conclusions only.
function alphaCell(v) {
  if (v === null || v === undefined) return undefinedCell();
  const band = v >= 0.8 ? 'reliable' : v >= 0.667 ? 'tentative' : v >= 0 ? 'not reliable' : 'below chance';
  return h('td', { title: band, 'data-band': band }, v.toFixed(2));
}

// Koo and Li (2016): below 0.50 poor, 0.50-0.75 moderate, 0.75-0.90 good, above 0.90 excellent.
function iccCell(v, candidates) {
  if (v === null || v === undefined) return undefinedCell();
  if (candidates < kMinIccCandidates || v < 0) {
    const why = candidates < kMinIccCandidates
      ? `only ${candidates} candidate${candidates === 1 ? '' : 's'} scored by every evaluator`
      : 'below 0: the evaluators differ more on one candidate than the candidates differ';
    return h('td', { class: 'not-meaningful', title: `${v.toFixed(2)}: ${why}`, 'data-band': 'not meaningful' },
      'not meaningful');
  }
  const band = v > 0.9 ? 'excellent' : v >= 0.75 ? 'good' : v >= 0.5 ? 'moderate' : 'poor';
  return h('td', { title: band, 'data-band': band }, v.toFixed(2));
}

/** The "Panel agreement" panel of session `s` (a session.get result). */
export function agreementPanel(s) {
  const names = s.criteria.map((c) => c.name);
  const cells = (statistics) => names.flatMap((n) => {
    const st = (statistics || {})[n] || {};
    return [alphaCell(st.alpha), alphaCell(st.alpha_ordinal), iccCell(st.icc_average, st.icc_candidates || 0)];
  });
  const rows = s.agreement.map((a) => h('tr', {}, h('td', {}, a.generation), cells(a.statistics)));
  if (s.panel_agreement) rows.push(h('tr', { class: 'total' }, h('td', {}, 'session'), cells(s.panel_agreement)));
  return h('section', { class: 'panel' },
    h('h2', {}, 'Panel agreement'),
    h('table', { id: 'agreement' },
      h('thead', {},
        h('tr', {}, h('th', { rowspan: 2 }, 'Generation'), names.map((n) => h('th', { colspan: 3 }, n))),
        h('tr', {}, names.flatMap(() => [h('th', {}, 'α'), h('th', {}, 'α ord.'), h('th', {}, 'ICC(2,k)')]))),
      h('tbody', {}, rows)),
    h('ul', { class: 'hint agreement-guide', id: 'agreement-guide' },
      h('li', {}, 'α, Krippendorff’s alpha (interval and ordinal): 1 is full agreement, 0 what chance ' +
        'gives. 0.80 or more is reliable, 0.67–0.80 allows tentative conclusions only, less is not ' +
        'reliable; below 0 the evaluators disagree more than chance would.'),
      h('li', {}, 'ICC(2,k): how reliable the panel’s mean score is, over the candidates every ' +
        'evaluator scored. Below 0.50 poor, 0.50–0.75 moderate, 0.75–0.90 good, above 0.90 ' +
        `excellent. Over fewer than ${kMinIccCandidates} such candidates, or below 0, it says nothing ` +
        'about the panel and is shown as “not meaningful” (the value is in the cell’s tooltip).'),
      h('li', {}, '—: undefined until two evaluators have scored the same candidates.')));
}
