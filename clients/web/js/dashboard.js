// The operator's dashboard: create and drive sessions, invite evaluators, watch scores arrive
// live, read the panel's agreement and the scores over generations, export, and step through a
// past session generation by generation.

import { Connection, tokenFromLocation } from './connection.js';
import { h, fill, withToken, showConnection } from './dom.js';
import { lineChart, COLOURS } from './charts.js';
import { agreementPanel } from './agreement.js';
import { EventLog } from './event_log.js';
import { generationOf, GenerationOf } from './labels.js';

const $ = (id) => document.getElementById(id);
const token = tokenFromLocation() || sessionStorage.getItem('odori.operator') || '';

const state = {
  spaces: [],
  sessions: [],
  selected: location.hash.match(/session=([^&]+)/)?.[1] || '',
  session: null, // session.get of the selected one
  report: null, // report.json of the selected one
  replay: null, // generation shown in replay, or null for live
  invites: JSON.parse(sessionStorage.getItem('odori.invites') || '{}'), // session -> [{name, url, invite}]
  events: new EventLog(),
};

if (!token) {
  showConnection($('connection'), 'signed-out', 'this page needs the operator token');
  showLogin('This page needs the operator token: open the dashboard link `odori serve` prints, ' +
    'or enter the token below.');
}
const connection = token
  ? new Connection({
      token,
      onReady: ready,
      onEvent,
      onState: (s, detail) => {
        showConnection($('connection'), s, detail);
        document.body.dataset.connection = s;
        if (s === 'closed') showLogin(detail);
      },
    })
  : null;

function showLogin(why) {
  sessionStorage.removeItem('odori.operator');
  fill($('main'),
    h('section', { class: 'panel login' },
      h('h2', {}, 'Operator sign-in'),
      why ? h('p', { class: 'error' }, why) : null,
      h('form', {
        class: 'form',
        onsubmit: (e) => {
          e.preventDefault();
          const value = e.target.querySelector('input').value.trim();
          location.hash = `token=${encodeURIComponent(value)}`;
          location.reload();
        },
      },
      h('label', { for: 'login-token' }, 'Token'),
      h('input', { id: 'login-token', type: 'password', required: true, autocomplete: 'off' }),
      h('button', { class: 'primary wide', type: 'submit' }, 'Sign in'),
      h('p', { class: 'hint wide' }, '`odori serve` prints the operator token and a dashboard link.'))));
}

async function ready(welcome) {
  if (welcome.role !== 'operator') {
    location.replace(`/?token=${encodeURIComponent(token)}`);
    return;
  }
  sessionStorage.setItem('odori.operator', token);
  // Keep the token out of the address bar (and out of screenshots and shared links).
  history.replaceState(null, '', location.pathname + (state.selected ? `#session=${state.selected}` : ''));
  const [spaces, sessions] = await Promise.all([
    connection.request('space.list'), connection.request('session.list')]);
  state.spaces = spaces.spaces;
  state.sessions = inNaturalOrder(sessions.sessions);
  renderCreate();
  renderRoutines();
  renderSessions();
  if (!state.selected && state.sessions.length) state.selected = state.sessions[state.sessions.length - 1].session;
  if (state.selected) await select(state.selected);
}

function onEvent(e) {
  state.events.add(e);
  if (e.session !== state.selected) return;
  if (e.name === 'generation.completed' || e.name === 'session.finished') state.report = null;
  refreshSoon();
}

let refreshTimer = null;
function refreshSoon() {
  if (refreshTimer) return;
  refreshTimer = setTimeout(async () => {
    refreshTimer = null;
    try {
      await loadSelected();
    } catch (e) { /* offline: the reconnect refreshes */ }
  }, 100);
}

async function select(id) {
  state.selected = id;
  state.replay = null;
  state.report = null;
  history.replaceState(null, '', `${location.pathname}#session=${id}`);
  await connection.follow(id);
  await loadSelected();
}

async function loadSelected() {
  const [s, list] = await Promise.all([
    connection.request('session.get', { session: state.selected }),
    connection.request('session.list'),
  ]);
  state.session = s;
  state.sessions = inNaturalOrder(list.sessions);
  if (!state.report || state.report.generations.length !== s.best.length) state.report = await fetchReport(s.session);
  renderSessions();
  renderDetail();
}

async function fetchExport(session, file) {
  const response = await fetch(`/sessions/${encodeURIComponent(session)}/${file}`, {
    headers: { Authorization: `Bearer ${token}` },
  });
  if (!response.ok) throw new Error(`${file}: ${response.status} ${await response.text()}`);
  return response;
}

async function fetchReport(session) {
  try {
    return await (await fetchExport(session, 'report.json')).json();
  } catch (e) {
    return null;
  }
}

async function download(file) {
  const s = state.session;
  const blob = await (await fetchExport(s.session, file)).blob();
  const a = h('a', { href: URL.createObjectURL(blob), download: `${s.session}-${file}` });
  document.body.append(a);
  a.click();
  a.remove();
}

// --- the session list and the creation form ---

// s1, s2, …, s10, s11: numbers inside names compare as numbers.
function inNaturalOrder(sessions) {
  return [...sessions].sort((a, b) => a.session.localeCompare(b.session, 'en', { numeric: true }));
}

function renderSessions() {
  $('summary').textContent = `${state.sessions.length} session${state.sessions.length === 1 ? '' : 's'}`;
  fill($('sessions'), state.sessions.map((s) =>
    h('li', {}, h('button', {
      type: 'button', 'aria-current': String(s.session === state.selected), title: `${s.session} · ${s.space} · ${s.phase}`,
      onclick: () => select(s.session),
    }, h('span', {}, `${s.session} · ${s.space}`), h('span', { class: `phase ${s.phase}` }, s.phase)))));
}

function renderCreate() {
  const select = $('c-space');
  fill(select, state.spaces.map((s) => h('option', { value: s.space }, s.space)));
  const limbsFor = () => {
    const space = state.spaces.find((s) => s.space === select.value);
    fill($('c-limbs'), (space ? space.limbs : []).map((l) =>
      h('label', {}, h('input', {
        type: 'checkbox', name: 'limb', value: l.limb,
        checked: l.free && l.elements > 1, disabled: l.elements < 2,
      }), ` ${l.limb} (${l.elements})`)));
  };
  select.onchange = limbsFor;
  limbsFor();
  $('create').onsubmit = createSession;
}

async function createSession(e) {
  e.preventDefault();
  const status = $('create-status');
  const number = (id) => Number($(id).value);
  const limbs = [...document.querySelectorAll('#c-limbs input:checked')].map((i) => i.value);
  const fields = {
    space: $('c-space').value, limbs,
    population: number('c-population'), generations: number('c-generations'), seed: number('c-seed'),
  };
  if ($('c-routines').checked) {
    delete fields.limbs;
    fields.routines = { length: number('c-length') };
    // A file name in the server's own music folder; the server says what is wrong with it.
    const music = $('c-music').value.trim();
    if (music) fields.routines.music = music;
  }
  if (number('c-panel')) fields.panel = number('c-panel');
  if (number('c-practice')) fields.practice = number('c-practice');
  if (number('c-repeats')) fields.repeats = number('c-repeats');
  if ($('c-reference').checked) fields.reference = true;
  if ($('c-machine').checked) fields.machine = {};
  try {
    const s = await connection.request('session.create', fields);
    status.className = 'wide';
    status.textContent = `Created ${s.session}.`;
    await select(s.session);
  } catch (err) {
    status.className = 'wide error';
    status.textContent = err.message;
  }
}

// --- routines, danced in physics ---

function renderRoutines() {
  const items = state.spaces.flatMap((s) => (s.routines || []).map((r) => ({ space: s.space, ...r })));
  if (!items.length) return fill($('routines'), h('p', { class: 'hint' }, 'The spaces hold no routine yet.'));
  const shown = h('div', { id: 'routine-shown', 'aria-live': 'polite' });
  fill($('routines'),
    h('ul', { class: 'sessions' }, items.map((r) => h('li', {},
      h('button', { type: 'button', 'data-routine': r.routine, onclick: () => playRoutine(r, shown) },
        h('span', {}, r.routine), h('span', { class: 'hint' }, `${r.steps} steps · ${r.seconds} s`))))),
    shown);
}

// The server plans the routine, dances it in Bullet and renders it (once; then it is kept).
async function playRoutine(r, shown) {
  const base = `/routines/${encodeURIComponent(r.space)}/${encodeURIComponent(r.routine)}`;
  fill(shown, h('p', { class: 'hint' }, `Dancing ${r.routine} in physics…`));
  try {
    const report = await (await checked(fetch(`${base}.json`, { headers: { Authorization: `Bearer ${token}` } }))).json();
    const x = report.result;
    const fit = report.dance_fit;
    const mm = (m) => (m === null || m === undefined ? '—' : `${(m * 1000).toFixed(1)} mm`);
    fill(shown,
      h('img', { src: withToken(`${base}.webp`, token), alt: `${r.routine} danced in simulation`, class: 'routine-video', width: 360, height: 360 }),
      h('p', { class: x.fell || x.exploded ? 'error' : 'status', id: 'balance-verdict' },
        x.fell ? `Fell at ${x.fall.time_s.toFixed(2)} s (${x.fall.reason})` : x.exploded ? 'The simulation became unstable' : 'Stayed balanced'),
      h('table', { class: 'balance' }, h('tbody', {},
        h('tr', {}, h('th', {}, 'Simulated'), h('td', {}, `${x.simulated_s} s`)),
        h('tr', {}, h('th', {}, 'Least ZMP margin'), h('td', {}, mm(x.min_zmp_margin_m))),
        h('tr', {}, h('th', {}, 'Least COM margin'), h('td', {}, mm(x.min_com_margin_m))),
        h('tr', {}, h('th', {}, 'Worst tracking'), h('td', {}, `${(x.max_tracking_error_rad * 180 / Math.PI).toFixed(1)}° (${x.max_tracking_joint})`)),
        // How it fits its rhythm and the ground: beside the human scores, never in fitness.
        fit ? h('tr', {}, h('th', {}, 'Beat alignment'), h('td', {}, fit.beat_alignment === null ? '—'
          : `${fit.beat_alignment.toFixed(2)} (σ ${fit.beat_alignment_sigma_s} s, ${fit.beats_from === 'steps' ? 'its keyposes as beats' : fit.beats_from})`)) : null,
        fit ? h('tr', {}, h('th', {}, 'Foot skating'), h('td', {},
          `${(fit.foot_skating.fraction * 100).toFixed(1)}% of contacts slide (> ${fit.foot_skating.slide_speed_m_s} m/s)`)) : null)));
  } catch (e) {
    fill(shown, h('p', { class: 'error' }, e.message));
  }
}

async function checked(responsePromise) {
  const response = await responsePromise;
  if (!response.ok) throw new Error(`${response.status}: ${await response.text()}`);
  return response;
}

// --- the selected session ---

function renderDetail() {
  const s = state.session;
  if (!s) return;
  const detail = $('detail');
  const scroll = window.scrollY;
  fill(detail,
    header(s),
    invitations(s),
    progress(s),
    state.replay === null ? sheet(s) : replay(s),
    charts(s),
    agreementPanel(s),
    state.events.panel(s.session, (id) => nameOf(s, id)));
  window.scrollTo(0, scroll);
}

// How the operator named an evaluator (its id is a hash of its token).
function nameOf(s, evaluator) {
  const joined = s.evaluators.find((e) => e.evaluator === evaluator);
  if (joined && joined.name) return joined.name;
  const invited = [...(s.invited || []), ...(state.invites[s.session] || [])].find((i) => i.invite === evaluator);
  return invited ? invited.name : `evaluator ${evaluator.slice(0, 8)}`;
}

function header(s) {
  const control = (action, label, enabled) =>
    h('button', {
      type: 'button', disabled: !enabled, 'data-action': action,
      onclick: async () => {
        if (action === 'close' && !confirm(`Close session ${s.session}? Evaluators can give no more ` +
          'scores and it cannot be started again. What is scored so far is kept.')) return;
        try {
          await connection.request('session.control', { session: s.session, action });
        } catch (err) {
          alert(err.message);
        }
      },
    }, label);
  return h('section', { class: 'panel' },
    h('h2', {}, h('span', {}, `Session ${s.session} · ${s.space}`), h('span', { class: `phase ${s.phase}` }, s.phase)),
    h('p', {}, `${GenerationOf(s.generation, s.generations)} · population ${s.population} · ` +
      `seed ${s.seed} · limbs ${s.limbs.join(', ')} · base posture ${s.base}` +
      (s.practice.length ? ` · ${s.practice.length} practice postures` : '')),
    s.checking ? h('p', { class: 'hint', id: 'checking' },
      `The robot is dancing ${s.checking} routine${s.checking === 1 ? '' : 's'} in simulation; ` +
      'evaluators see a routine only once it has stood.') : null,
    s.machine && s.machine.learning ? h('p', { class: 'hint', id: 'learning' },
      'The machine evaluator is learning from the panel\'s scores; the next generation follows.') : null,
    s.fallen ? h('p', { class: 'hint' },
      `${s.fallen} routine${s.fallen === 1 ? '' : 's'} fell in simulation: never shown, learned as falls, ` +
      'and replaced.') : null,
    h('div', { class: 'controls' },
      control('start', 'Start', s.phase === 'created'),
      control('pause', 'Pause', s.phase === 'running'),
      control('resume', 'Resume', s.phase === 'paused'),
      control('close', 'Close', s.phase === 'running' || s.phase === 'paused' || s.phase === 'created'),
      h('button', { type: 'button', onclick: () => download('scores.csv') }, 'Export CSV'),
      h('button', { type: 'button', onclick: () => download('report.json') }, 'Export JSON'),
      h('button', {
        type: 'button', disabled: !(state.report && state.report.generations.length),
        onclick: () => { state.replay = state.replay === null ? 0 : null; renderDetail(); },
      }, state.replay === null ? 'Replay generations' : 'Back to live')));
}

function invitations(s) {
  const mine = state.invites[s.session] || [];
  const input = h('input', { id: 'invite-name', placeholder: 'evaluator name', maxlength: 128, 'aria-label': 'evaluator name' });
  return h('section', { class: 'panel' },
    h('h2', {}, 'Evaluators'),
    h('form', {
      class: 'controls',
      onsubmit: async (e) => {
        e.preventDefault();
        const name = input.value.trim();
        if (!name) return;
        try {
          const r = await connection.request('invite.create', { session: s.session, name });
          state.invites[s.session] = [...mine, { name, url: r.url, invite: r.invite }];
          sessionStorage.setItem('odori.invites', JSON.stringify(state.invites));
          renderDetail();
          refreshSoon(); // the server's list of who is invited now holds her
        } catch (err) {
          alert(err.message);
        }
      },
    }, input, h('button', { type: 'submit', class: 'primary' }, 'Invite')),
    h('ul', { class: 'invites' }, mine.map((i) => {
      const link = h('input', { readonly: true, value: i.url, 'aria-label': `link for ${i.name}` });
      return h('li', {}, h('strong', {}, i.name), link,
        h('button', {
          type: 'button',
          onclick: async (e) => {
            link.select();
            try { await navigator.clipboard.writeText(i.url); } catch (err) { document.execCommand('copy'); }
            e.target.textContent = 'Copied';
          },
        }, 'Copy link'),
        h('button', {
          type: 'button',
          onclick: async () => {
            await connection.request('invite.revoke', { session: s.session, invite: i.invite }).catch((err) => alert(err.message));
            state.invites[s.session] = mine.filter((x) => x !== i);
            sessionStorage.setItem('odori.invites', JSON.stringify(state.invites));
            renderDetail();
            refreshSoon();
          },
        }, 'Revoke'));
    })),
    h('p', { class: 'hint' }, 'Links are shown only here, once: the server keeps only their hashes.'));
}

// When an invitation was made, in the browser's own time ("14:05", or "24 Dec 14:05" another day).
function invitedAt(iso) {
  const t = new Date(iso);
  if (Number.isNaN(t.getTime())) return '';
  const time = t.toLocaleTimeString([], { hour: '2-digit', minute: '2-digit' });
  return t.toDateString() === new Date().toDateString()
    ? `at ${time}` : `on ${t.toLocaleDateString([], { day: 'numeric', month: 'short' })} ${time}`;
}

function progress(s) {
  const total = s.evaluators.reduce((n, e) => n + e.scores, 0);
  // Evaluators invited who have not opened their link yet are on the panel too: the server
  // keeps the list, so it is the same in every browser.
  const invited = (s.invited || []).filter((i) => !s.evaluators.some((e) => e.evaluator === i.invite));
  return h('section', { class: 'panel' },
    h('h2', {}, 'Progress', h('span', { class: 'hint', id: 'score-total' }, `${total} scores in all`)),
    s.evaluators.length === 0 && invited.length === 0
      ? h('p', { class: 'hint' }, 'No evaluator has been invited or has joined yet.')
      : h('table', {},
        h('thead', {}, h('tr', {}, h('th', {}, 'Evaluator'), h('th', {}, 'This generation'), h('th', {}, 'Scores in all'),
          s.evaluators.some((e) => e.checks) ? h('th', {}, 'Checks') : null)),
        h('tbody', {}, s.evaluators.map((e) =>
          h('tr', { 'data-evaluator': e.evaluator },
            h('td', {}, `${nameOf(s, e.evaluator)}${e.revoked ? ' (revoked)' : ''}`),
            h('td', {}, `${e.done} of ${e.of}`), h('td', { class: 'scores' }, e.scores),
            e.checks ? h('td', { class: 'checks' },
              `reference low ${e.checks.reference_low} of ${e.checks.reference_shown}` +
                (e.checks.repeats ? ` · repeats ±${e.checks.repeat_difference.toFixed(1)}` : ''),
              e.checks.flags.map((f) => h('div', { class: 'error' }, `⚑ ${f}`))) : null)),
          invited.map((i) => h('tr', { 'data-invite': i.invite, class: 'invited' },
            h('td', {}, i.name), h('td', { title: `invited at ${i.invited_at}` },
              `invited ${invitedAt(i.invited_at)}, has not opened the link yet`), h('td', { class: 'scores' }, 0),
            s.evaluators.some((e) => e.checks) ? h('td', {}) : null)))),
    machine(s));
}

// What the machine evaluator did in each generation: how the candidates were shared out and
// how well it predicted the panel on candidates it had not learned from, against a typical
// member of the panel (sessions created now; older ones were trusted at an alpha threshold).
function machine(s) {
  if (!s.machine)
    return h('p', { class: 'hint' }, 'Machine evaluator: not used in this session; every candidate is scored by people.');
  const fixed = (x, n = 2) => (x === null || x === undefined ? '—' : x.toFixed(n));
  const rater = s.machine.trust === 'like_a_rater';
  const vary = s.machine.indistinct === 'vary' || s.machine.indistinct === 'vary_and_floor';
  const floor = s.machine.indistinct === 'vary_and_floor';
  // Judged on fitness (the mean over the criteria, which selection uses), the columns show
  // what trust was judged on.
  const onFitness = rater && s.machine.trust_on === 'fitness';
  const judged = (m, key) => (onFitness && m.fitness ? m.fitness[key] : m[key]);
  const rule = rater ?
      ` · scores alone once it agrees with the panel${
          onFitness ? ' on fitness' : ''} as well as a typical member does; people then check ${
          Math.round(100 * s.machine.min_share)}%` :
      ` · scores alone once α ≥ ${fixed(s.machine.threshold)}`;
  const last = s.machine.generations[s.machine.generations.length - 1];
  return h(
      'div', {class: 'machine'},
      h('h3', {}, 'Machine evaluator',
        h('span', {class: 'hint'},
          ` ${s.machine.human_ratings} human ratings` + rule +
              (s.machine.pool > 1 ? ` · picks each generation from ${s.machine.pool}× as many` :
                                    '') +
              (s.machine.pool > 1 && s.machine.ahead > 0 ?
                   `, bred ${s.machine.ahead} generations ahead on its estimates` :
                   ''))),
      rater && last && last.panel_indistinct ?
          h('p', {class: 'warning', id: 'panel-indistinct', role: 'status'},
            'The panel cannot tell these candidates apart: its members agree with each other below α 0.2. Rating near-identical postures buys little.' +
                (vary ? (s.machine.full_when_trusted ?
                             ' The next generation is more varied, and smaller unless the machine scores most of it.' :
                             ' The next generation is smaller and more varied.') : '') +
                (floor ? ' The machine must agree at α 0.2 itself to be trusted.' : '')) :
          null,
      h('table', {},
        h('thead', {},
          h('tr', {}, h('th', {}, 'Generation'), h('th', {}, 'People / machine'),
            h('th', {}, onFitness ? 'Agreement, fitness (α)' : 'Agreement (α)'),
            rater ? h('th', {}, onFitness ? 'Typical member, fitness (α)' : 'Typical member (α)') :
                    null,
            rater ? h('th', {}, 'Confidence') : null, h('th', {}, 'Error (RMSE)'))),
        h('tbody', {},
          s.machine.generations.map(
              (m) =>
                  h('tr', {'data-generation': m.generation},
                    h('td', {}, m.varied ? `${m.generation} (varied)` : m.generation),
                    h('td', {},
                      m.trusted ? `${m.human} / ${m.machine}` : `${m.human} / — (learning)`),
                    h('td', {}, fixed(judged(m, 'agreement'))),
                    rater ? h('td', {}, fixed(judged(m, 'typical_rater'))) : null,
                    rater ?
                        h('td', {},
                          m.pooled ? `${Math.round(100 * m.confidence)}% (${m.pooled} candidates)` :
                                     '—') :
                        null,
                    h('td', {}, fixed(m.rmse)))))),
      h('p', {class: 'hint'},
        'Agreement and error are measured at the end of each generation on the candidates people scored that the machine had not learned from' +
            (onFitness ?
                 '; agreement on fitness, the mean over the criteria that selection goes by.' :
                 '.')));
}

function sheet(s) {
  const best = s.best.length ? s.best[s.best.length - 1] : null;
  return h('section', { class: 'panel' },
    h('h2', {}, `${GenerationOf(s.generation, s.generations)}: candidates`),
    h('div', { class: 'sheet' }, s.candidates.map((c) =>
      h('figure', {},
        // A routine danced to music is a video with its sound; other candidates are pictures.
        /\.mp4$/.test(c.image)
          ? h('video', { src: withToken(c.image, token), controls: true, preload: 'metadata', 'aria-label': `candidate ${c.candidate}, with its music`, width: 160, height: 160 })
          : h('img', { src: withToken(c.image, token), alt: `candidate ${c.candidate}`, loading: 'lazy', width: 160, height: 160 }),
        h('figcaption', {}, c.scored_by === 'machine' ? `${c.candidate} · machine` : c.candidate)))),
    best ? h('div', {},
      h('h3', {}, 'Best so far'),
      h('figure', { class: 'sheet' }, h('img', {
        src: withToken(`/renders/${s.session}.${best.candidate}.png`, token), alt: `best candidate ${best.candidate}`, width: 160, height: 160,
      }), h('figcaption', {}, `${best.candidate} · generation ${best.generation} · fitness ${best.fitness.toFixed(2)}`)))
      : null);
}

function replay(s) {
  const report = state.report;
  const g = Math.min(state.replay, report.generations.length - 1);
  const generation = report.generations[g];
  const ranked = [...generation.candidates].sort((a, b) => b.fitness - a.fitness);
  const step = (d) => () => { state.replay = Math.max(0, Math.min(report.generations.length - 1, g + d)); renderDetail(); };
  return h('section', { class: 'panel', id: 'replay' },
    h('h2', {}, `Replay: ${generationOf(g, report.generations.length)}`,
      h('span', { class: 'controls' },
        h('button', { type: 'button', onclick: step(-1), disabled: g === 0 }, '◀ Previous'),
        h('button', { type: 'button', onclick: step(1), disabled: g === report.generations.length - 1 }, 'Next ▶'))),
    h('div', { class: 'sheet' }, ranked.map((c, i) =>
      h('figure', { class: i === 0 ? 'best' : '' },
        h('img', { src: withToken(`/renders/${s.session}.${c.candidate}.png`, token), alt: `candidate ${c.candidate}`, loading: 'lazy', width: 160, height: 160 }),
        h('figcaption', {}, `${i + 1}. ${c.candidate} · ${c.fitness.toFixed(2)}`,
          ...Object.entries(c.criteria).map(([name, v]) => h('div', {}, `${name}: ${v.final.toFixed(2)} (${v.count})`)),
          // Measured in physics beside the panel's scores; never part of fitness.
          c.beat_alignment === undefined ? null : h('div', { class: 'hint' }, `beat alignment ${c.beat_alignment.toFixed(2)}`),
          c.foot_skating === undefined ? null : h('div', { class: 'hint' }, `foot skating ${(c.foot_skating * 100).toFixed(0)}%`))))));
}

function charts(s) {
  const report = state.report;
  if (!report || report.generations.length === 0)
    return h('section', { class: 'panel' }, h('h2', {}, 'Scores over generations'),
      h('p', { class: 'hint' }, 'The chart appears when the first generation is complete.'));
  const series = [];
  for (const c of report.criteria) {
    const finals = (gen) => gen.candidates.map((k) => k.criteria[c.name].final);
    series.push({ name: `${c.name}, mean`, points: report.generations.map((gen) => [gen.generation, mean(finals(gen))]) });
    series.push({ name: `${c.name}, best`, dashed: true, points: report.generations.map((gen) => [gen.generation, Math.max(...finals(gen))]) });
  }
  const lo = Math.min(...report.criteria.map((c) => c.min)), hi = Math.max(...report.criteria.map((c) => c.max));
  return h('section', { class: 'panel' }, h('h2', {}, 'Scores over generations'),
    lineChart(series, { yMin: lo, yMax: hi, xLabel: 'generation (counted from 0)', title: 'final scores per criterion over generations' }),
    h('div', { class: 'legend' }, series.map((x, i) =>
      h('span', {}, h('span', { class: 'swatch', style: `background:${COLOURS[i % COLOURS.length]}` }), x.name))),
    newElements(report));
}

// The paper's report: how the panel scored the new (imagined) elements of each evolving limb.
function newElements(report) {
  if (!report.new_elements || report.new_elements.length === 0) return null;
  return h('div', { class: 'new-elements' },
    h('h3', {}, 'New elements per limb'),
    h('table', {},
      h('thead', {}, h('tr', {}, h('th', {}, 'Limb'), report.criteria.map((c) => h('th', {}, `${c.name} (mean)`)),
        h('th', {}, 'Candidates'), h('th', {}, 'Human ratings'))),
      h('tbody', {}, report.new_elements.map((l) => h('tr', { 'data-limb': l.limb },
        h('td', {}, `${l.limb} ${l.title}`),
        report.criteria.map((c) => h('td', {}, l.mean[c.name] === undefined ? '—' : l.mean[c.name].toFixed(2))),
        h('td', {}, l.machine_candidates ? `${l.candidates} (+${l.machine_candidates} by the machine)` : l.candidates),
        h('td', {}, l.human_ratings))))));
}

function mean(values) {
  return values.reduce((a, b) => a + b, 0) / (values.length || 1);
}

window.odori = { state, connection };
