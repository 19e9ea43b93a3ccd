// The evaluator's page: one candidate at a time, its criteria as buttons, scores kept in an
// outbox (localStorage) until the server acknowledges them, so a lost connection or a reload
// never loses a score and resending under the same score_id never counts one twice. The
// numbered strip of candidates opens any of them again: a scored one shows the score given,
// and submitting it sends a revision (score.submit with `revises`) while the generation is open.

import { Connection, tokenFromLocation } from './connection.js';
import { h, fill, withToken, showConnection } from './dom.js';
import { generationOf } from './labels.js';
import { Outbox } from './outbox.js';

const $ = (id) => document.getElementById(id);
const token = tokenFromLocation();
const storageKey = (what) => `odori.${what}.${token.slice(-16)}`;

const state = {
  session: null,  // session.get result
  items: [],      // this generation's candidates in this evaluator's order
  current: null,  // the candidate (or practice item) shown
  practicing: false,
  practiceIndex: 0,
  view: 0,
  beside: '',  // what is shown beside the candidate: '', 'base' or 'parent' (its learned parent)
  active: 0,   // index of the criterion digits go to
  drafts: new Map(),                         // candidate -> {values: {name: n}, comment}
  outbox: new Outbox(storageKey('outbox')),  // scores not yet acknowledged
  saved: new Set(),                          // candidates acknowledged in this generation
  given: new Map(),                          // candidate -> its score as the server holds it
  revising: null,  // the scored candidate opened again from the strip, if any
  message: '',                               // what became of the last score
  closed: '',  // why this link admits no one (then nothing else is shown)
};

const connection = token
  ? new Connection({
      token,
      onReady: ready,
      onEvent: (e) => {
        if (e.name === 'score.accepted') state.saved.add(e.data.candidate);
        // Scores kept while the session was paused go out as soon as it runs again.
        if (e.name === 'session.resumed') flushOutbox();
        if (e.name !== 'panel.joined') refreshSoon();
      },
      onState: (s, detail) => {
        showConnection($('connection'), s, detail);
        document.body.dataset.connection = s;
        if (s === 'closed') {
          state.closed = `This link no longer works: ${detail}. Ask the session’s operator for a new one.`;
          render();
        }
      },
    })
  : null;

if (!token) {
  showConnection($('connection'), 'signed-out', 'this page needs an invitation link');
  state.closed = 'This page needs an invitation link (the address the operator sent you, with ' +
    '“?token=” in it). Ask the session’s operator for yours.';
  render();
}

async function ready(welcome) {
  if (welcome.role === 'operator') {
    location.replace(`/operator.html#token=${encodeURIComponent(token)}`);
    return;
  }
  await connection.follow(welcome.session);
  await refresh();
  await flushOutbox();
}

let refreshTimer = null;
function refreshSoon() {
  if (refreshTimer) return;
  refreshTimer = setTimeout(() => {
    refreshTimer = null;
    refresh().catch(() => {});
  }, 50);
}

async function refresh() {
  const s = await connection.request('session.get', { session: connection.welcome.session });
  if (!state.session || state.session.generation !== s.generation) {
    state.saved.clear();
    state.given.clear();
    state.revising = null;
  }
  for (const c of s.candidates) {
    if (c.scored) state.saved.add(c.candidate);
    if (c.score) state.given.set(c.candidate, c.score);
  }
  state.session = s;
  state.items = s.candidates;
  preload(s);
  const practiceDone = localStorage.getItem(storageKey('practice')) === 'done';
  if (!practiceDone && s.practice.length > 0 && !state.practicing && state.saved.size === 0) {
    state.practicing = true;
    state.practiceIndex = 0;
  }
  pickCurrent();
  render();
}

// Fetches the generation's pictures ahead (the server lets the browser cache them), so that
// scoring goes on with pictures through a short loss of the network.
const preloaded = new Set();
function preload(s) {
  const size = s.base_image ? state.pictureSize || pictureSize($('candidate')) : '';
  for (const item of [...s.practice, ...s.candidates]) {
    const src = withToken(item.image, token, {w: size, h: size});
    if (preloaded.has(src)) continue;
    preloaded.add(src);
    new Image().src = src;
  }
}

// Sends every unacknowledged score again (same score_id: the server counts it once).
async function flushOutbox() {
  for (const fields of [...state.outbox.values()]) await send(fields);
}

async function send(fields) {
  const candidate = fields.candidate;
  try {
    await connection.request('score.submit', fields);
    state.outbox.remove(fields.score_id);
    state.saved.add(candidate);
    state.given.set(candidate, { score_id: fields.score_id, scores: fields.scores, comment: fields.comment || '' });
    state.message = fields.revises
      ? `Saved: the server has your changed score for ${candidate}; it replaces the one before.`
      : `Saved: the server has your score for ${candidate}.`;
  } catch (e) {
    if (e.code === 'offline') {
      state.message = 'Offline: your score is kept here and will be sent when the connection is back.';
    } else if (e.code === 'conflict' && !e.field && /\bpaused\b/.test(e.message)) {
      state.message = `Kept here: the session is paused. Your score for ${candidate} is sent when ` +
        'the operator resumes it.';
    } else if (e.code === 'generation_closed') {
      // The generation completed before the change arrived: the score given before stands.
      state.outbox.remove(fields.score_id);
      state.message = `Not changed: the generation of ${candidate} has completed, so its scores ` +
        'are final. Your earlier score for it stands.';
    } else if (e.field === 'revises') {
      // The score changed meanwhile (another tab): look again at what the server holds.
      state.outbox.remove(fields.score_id);
      state.message = `Not changed: your score for ${candidate} was changed elsewhere meanwhile ` +
        '(is this link open in another tab?). Open it again to see it.';
      refreshSoon();
    } else if (e.code === 'conflict' && e.field === 'candidate') {
      // This link scored the candidate already, in another tab or window: that score stands.
      state.outbox.remove(fields.score_id);
      state.saved.add(candidate);
      state.message = `Not counted twice: you had already scored ${candidate} (is this link open ` +
        'in another tab or window?). The server keeps your first score.';
    } else {
      // Refused for good (the candidate is no longer given to you, a value is out of range).
      state.outbox.remove(fields.score_id);
      state.message = `Not counted: ${e.message}`;
    }
  }
  render();
}

function pending(candidate) {
  return state.outbox.holds(candidate);
}

function pickCurrent() {
  const before = state.current && state.current.candidate;
  choose();
  if ((state.current && state.current.candidate) !== before) state.active = 0;
}

function choose() {
  if (state.practicing) {
    const item = state.session.practice[state.practiceIndex];
    state.current = item ? { candidate: `practice ${state.practiceIndex + 1}`, image: item.image, practice: true } : null;
    return;
  }
  const open = state.items.find((c) => !state.saved.has(c.candidate) && !pending(c.candidate));
  // A scored candidate opened again from the strip stays until its change is submitted.
  const again = state.revising && state.items.find((c) => c.candidate === state.revising);
  if (again && !pending(again.candidate)) {
    state.current = again;
    return;
  }
  state.revising = null;
  if (!state.current || state.current.practice || state.saved.has(state.current.candidate) ||
      pending(state.current.candidate) || !state.items.some((c) => c.candidate === state.current.candidate))
    state.current = open || null;
}

function notice(text, ...extra) {
  const n = $('notice');
  fill(n, h('p', {}, text), ...extra);
  n.hidden = false;
}

// Only what the evaluator can act on is shown: a screen that says why there is nothing to score
// (not started, paused, all scored, finished, a link that no longer works) hides the controls.
function render() {
  if (state.closed) {
    $('stage').hidden = true;
    fill($('strip'));
    notice(state.closed);
    return;
  }
  const s = state.session;
  if (!s) return;
  const done = state.items.filter((c) => state.saved.has(c.candidate)).length;
  const waiting = state.outbox.size;
  // The place of the candidate shown, which is not the saved count plus one while some wait.
  const shown = state.current ? state.items.findIndex((c) => c.candidate === state.current.candidate) : -1;
  $('progress').textContent = state.practicing
    ? `Practice ${state.practiceIndex + 1} of ${s.practice.length}`
    : `${shown >= 0 ? `${shown + 1} of ${state.items.length}` : `${done} of ${state.items.length} scored`}` +
      ` · ${generationOf(s.generation, s.generations)}` +
      (waiting ? ` · ${waiting} waiting for the server` : '');
  renderStrip();

  let why = '';
  if (s.phase === 'created')
    why = 'The session has not started yet. This page shows the first candidate by itself as soon ' +
      'as the operator starts it.';
  else if (s.phase === 'paused')
    why = 'The operator has paused the session, so scores cannot be given for now. Your scores so ' +
      'far are saved and your place is kept: scoring goes on here as soon as the operator resumes it.';
  else if (s.phase === 'closed') why = 'The operator has closed this session: there is nothing more to score. Thank you!';
  else if (s.phase === 'finished') why = 'The session is finished: there is nothing more to score. Thank you for your scores!';
  else if (!state.current && state.items.length === 0 && s.checking > 0)
    why = 'The robot is first dancing these routines in simulation, so that you only see those it ' +
      'can dance without falling. They will appear here by themselves.';
  else if (!state.current && state.items.length === 0) why = 'Waiting for the next generation…';
  else if (!state.current && s.checking > 0 && !waiting)
    // Routines join the generation as the robot dances them: this one is not finished yet.
    why = `You have scored every routine ready so far. The robot is still dancing ${s.checking} ` +
      `more in simulation; the next one appears here by itself as soon as it stands.`;
  else if (!state.current)
    why = waiting
      ? 'Sending your last scores…'
      : 'You have scored every candidate of this generation. The next one will appear here by itself.';
  if (why && !(s.phase === 'paused' && state.practicing)) {
    $('stage').hidden = true;
    // What became of the last score stays in view (the status line is on the hidden stage).
    const last = state.message && !state.practicing
      ? h('p', { class: 'status', role: 'status', 'data-tone': toneOf(state.message) }, state.message) : null;
    const kept = waiting && s.phase === 'paused'
      ? h('p', {}, `${waiting} score${waiting === 1 ? ' is' : 's are'} kept on this device and sent then.`) : null;
    notice(why, kept, last);
    return;
  }
  $('notice').hidden = true;
  $('stage').hidden = false;
  renderItem();
}

function toneOf(message) {
  return /^(Saved|Practice done)/.test(message) ? 'ok' : 'warn';
}

// The generation's candidates as numbered buttons: any of them opens; a scored one shows the
// score given, to change while the generation is open.
function renderStrip() {
  if (state.practicing) return fill($('strip'));
  const running = state.session && state.session.phase === 'running';
  const focused = document.activeElement && document.activeElement.closest &&
    document.activeElement.closest('#strip') ? document.activeElement.dataset.candidate : null;
  fill(
    $('strip'),
    state.items.map((c, i) => {
      const mark = state.saved.has(c.candidate) ? 'saved' : pending(c.candidate) ? 'pending' : 'open';
      const label = {
        saved: running ? 'scored; open it to change your score' : 'scored',
        pending: 'waiting for the server',
        open: 'not scored',
      }[mark];
      const current = state.current && state.current.candidate === c.candidate;
      return h('button', {
        type: 'button',
        class: `dot ${mark}${current ? ' current' : ''}`,
        title: `${i + 1}: ${c.candidate}, ${label}`,
        'aria-label': `Candidate ${i + 1} of ${state.items.length}: ${label}`,
        'aria-current': current ? 'true' : null,
        'data-candidate': c.candidate,
        disabled: pending(c.candidate) || !running,
        onclick: () => openCandidate(c.candidate),
      }, String(i + 1));
    }),
  );
  if (focused) {
    const again = $('strip').querySelector(`[data-candidate="${CSS.escape(focused)}"]`);
    if (again && !again.disabled) again.focus();
  }
}

// Shows a candidate chosen from the strip; a scored one with its score selected, so that
// submitting it again changes that score.
function openCandidate(candidate) {
  const c = state.items.find((x) => x.candidate === candidate);
  if (!c || pending(candidate)) return;
  const given = state.saved.has(candidate) ? state.given.get(candidate) : null;
  if (given) {
    state.drafts.set(candidate, { values: { ...given.scores }, comment: given.comment || '' });
    state.revising = candidate;
    state.message = `You scored ${candidate} already: change what you like and submit to replace ` +
      'that score (Escape keeps it).';
  } else {
    state.revising = null;
    state.message = '';
  }
  state.current = c;
  state.active = 0;
  state.view = 0;
  render();
  // The keyboard goes on from the candidate's first criterion, its choice selected.
  const first = $('criteria').querySelector('fieldset');
  const focus = first && (first.querySelector('button.value[aria-checked="true"]') || first.querySelector('button.value'));
  if (focus) focus.focus();
}

// Pictures are asked for at the size they are shown times the screen's pixel ratio, rounded up
// to one of a few sizes so that the server's cache and the browser's serve them again.
const PICTURE_STEPS = [240, 320, 480, 640, 800, 960, 1280, 1600];
function pictureSize(img) {
  const shown = img.getBoundingClientRect().width || img.width;
  const wanted = Math.ceil(shown * (window.devicePixelRatio || 1));
  return String(
      PICTURE_STEPS.find((step) => step >= wanted) || PICTURE_STEPS[PICTURE_STEPS.length - 1]);
}
state.pictureSize = '';

// What B and the button go through for this candidate: nothing beside it, the base posture,
// and for an imagined candidate the learned posture it came from.
function besideChoices(c) {
  const s = state.session;
  if (!s || !s.base_image || !c || c.practice) return [''];
  return c.parent_image ? ['', 'base', 'parent'] : ['', 'base'];
}
function nextBeside() {
  const choices = besideChoices(state.current);
  state.beside = choices[(Math.max(0, choices.indexOf(state.beside)) + 1) % choices.length];
}

function renderItem() {
  const s = state.session;
  const c = state.current;
  const views = s.views;
  const view = views[state.view % views.length];
  // A routine danced to music is a video with its sound (MP4); other candidates are pictures.
  const video = /\.mp4$/.test(c.image);
  const img = video ? $('candidate-video') : $('candidate');
  $('candidate').hidden = video;
  $('candidate-video').hidden = !video;
  // The base posture (or the learned parent) beside the candidate, in the same view and framing
  // ("basic feature retention" is judged against it); not beside practice items, which are
  // learned postures themselves.
  const choices = besideChoices(c);
  // A candidate without a learned parent shows the base posture instead.
  const beside = choices.includes(state.beside) ? state.beside :
      state.beside && choices.includes('base')  ? 'base' :
                                                  '';
  $('compare').hidden = choices.length < 2;
  $('compare').setAttribute('aria-pressed', String(!!beside));
  $('compare-label').textContent =
      beside === 'parent' ? 'Learned parent beside it' : 'Base posture beside it';
  $('pair').classList.toggle('compare', !!beside);
  $('base-figure').hidden = !beside;
  $('candidate-caption').hidden = !beside;
  $('candidate-caption').textContent = `Candidate ${c.candidate}`;
  $('base-caption').textContent =
      beside === 'parent' ? 'Learned parent (what it was imagined from)' : 'Base posture';
  // A routine is a video at the server's size; a posture is drawn at the size shown.
  const posture = view !== 'motion';
  const size = posture ? pictureSize(img) : '';
  if (posture) state.pictureSize = size;
  const picture = {view: view === views[0] ? '' : view, w: size, h: size};
  const src = withToken(c.image, token, picture);
  if (img.dataset.src !== src) {
    img.dataset.src = src;
    img.src = src;
  }
  // A routine session's candidates are the robot dancing in simulation (an animated picture).
  const label = view === 'motion'
    ? `Candidate ${c.candidate}: the robot dancing the routine, in simulation${video ? ', with its music' : ''}`
    : `${c.practice ? 'Practice posture' : `Candidate ${c.candidate}`}, ${view} view`;
  if (video) img.setAttribute('aria-label', label);
  else img.alt = label;
  if (beside) {
    const base = $('base');
    const baseSrc = beside === 'parent' ?
        withToken(c.parent_image, token, picture) :
        withToken(s.base_image, token, {...picture, frame: c.candidate});
    if (base.dataset.src !== baseSrc) {
      base.dataset.src = baseSrc;
      base.src = baseSrc;
    }
    base.alt = beside === 'parent' ?
        `The learned posture candidate ${c.candidate} was imagined from, ${view} view` :
        `The base posture, ${view} view`;
  }
  // The legend names what the picture's colours mean; practice items have nothing tinted.
  $('legend').hidden = !posture;
  for (const item of $('legend').querySelectorAll('[data-when="changed"]'))
    item.hidden = !!c.practice;
  fill(
    $('views'),
    views.length < 2 ? [] : views.map((v, i) =>
      h('button', {
        type: 'button', role: 'tab', class: 'view',
        'aria-selected': String(i === state.view % views.length),
        onclick: () => { state.view = i; render(); },
      }, v),
    ),
  );
  const banner = $('banner');
  banner.hidden = !c.practice;
  banner.textContent = c.practice ? 'Practice — this score is not counted' : '';
  $('item-title').textContent = c.practice ? 'Practice posture' : `Candidate ${c.candidate}`;

  const draft = draftOf(c.candidate);
  // Redrawing replaces the buttons: keep the keyboard focus on the same one.
  const focused = document.activeElement && document.activeElement.dataset
    ? { ...document.activeElement.dataset } : {};
  fill(
    $('criteria'),
    s.criteria.map((k, ci) => {
      const values = [];
      for (let v = k.min; v <= k.max; ++v) values.push(v);
      // Up to ten values stay on one row, down to a phone's width.
      const columns = values.length <= 10 ? `grid-template-columns: repeat(${values.length}, minmax(0, 1fr))` : null;
      return h('fieldset', { class: `criterion${ci === state.active ? ' active' : ''}` },
        h('legend', {}, k.name, h('span', { class: 'range' }, ` (${k.min} low – ${k.max} high)`)),
        k.description ? h('p', { class: 'definition' }, k.description) : null,
        h('div', { class: 'values', role: 'radiogroup', 'aria-label': k.name, style: columns },
          values.map((v) =>
            h('button', {
              type: 'button', class: 'value', role: 'radio',
              'aria-checked': String(draft.values[k.name] === v),
              'aria-label': `${k.name}: ${v}`,
              'data-criterion': k.name, 'data-value': v,
              onclick: () => { draft.values[k.name] = v; state.active = Math.min(ci + 1, s.criteria.length - 1); render(); },
            }, String(v)),
          )));
    }),
  );
  if (focused.criterion) {
    const again = $('criteria').querySelector(
      `[data-criterion="${CSS.escape(focused.criterion)}"][data-value="${focused.value}"]`);
    if (again) again.focus();
  }
  const comment = $('comment');
  if (document.activeElement !== comment) comment.value = draft.comment || '';
  const complete = s.criteria.every((k) => draft.values[k.name] !== undefined);
  $('submit').disabled = !complete || (s.phase !== 'running' && !c.practice);
  $('submit').textContent = c.practice ? 'Next practice posture '
    : state.revising === c.candidate ? 'Submit changed score ' : 'Submit score ';
  $('submit').append(h('kbd', {}, 'Enter'));
  $('status').textContent = state.message;
  $('status').dataset.tone = toneOf(state.message);
}

function draftOf(candidate) {
  if (!state.drafts.has(candidate)) state.drafts.set(candidate, { values: {}, comment: '' });
  return state.drafts.get(candidate);
}

function submit() {
  const s = state.session;
  const c = state.current;
  if (!s || !c) return;
  const draft = draftOf(c.candidate);
  if (!s.criteria.every((k) => draft.values[k.name] !== undefined)) {
    state.message = 'Give every criterion a score first.';
    return render();
  }
  if (c.practice) {
    state.practiceIndex += 1;
    if (state.practiceIndex >= s.practice.length) {
      state.practicing = false;
      localStorage.setItem(storageKey('practice'), 'done');
      state.message = 'Practice done. The real candidates start now; these scores count.';
    }
    pickCurrent();
    return render();
  }
  if (s.phase !== 'running') return;
  const fields = {
    session: s.session,
    candidate: c.candidate,
    score_id: `${c.candidate}-${crypto.getRandomValues(new Uint32Array(2)).join('')}`,
    scores: { ...draft.values },
  };
  if (draft.comment) fields.comment = draft.comment;
  // A change of a score given before names the version it replaces.
  const given = state.revising === c.candidate ? state.given.get(c.candidate) : null;
  if (given) fields.revises = given.score_id;
  state.revising = null;
  state.outbox.add(fields);
  state.message = given ? `Sending your changed score for ${c.candidate}…` : `Sending your score for ${c.candidate}…`;
  state.view = 0;
  pickCurrent();
  render();
  send(fields);
}

$('scoring').addEventListener('submit', (e) => {
  e.preventDefault();
  submit();
});
$('compare').addEventListener('click', () => {
  nextBeside();
  render();
});
// A wider or narrower window (or another screen) may want pictures of another size.
let resizeTimer = null;
window.addEventListener('resize', () => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(() => {
    if (state.current && !$('stage').hidden) render();
  }, 150);
});
$('comment').addEventListener('input', (e) => {
  if (state.current) draftOf(state.current.candidate).comment = e.target.value;
});
// A picture or video that failed (offline, server busy) is asked for again, a little later each
// time.
let pictureRetries = 0;
for (const [id, loaded] of [['candidate', 'load'], ['candidate-video', 'loadeddata']]) {
  $(id).addEventListener('error', (e) => {
    const img = e.target;
    if (!img.dataset.src) return;
    $('status').textContent = 'The picture did not load; trying again…';
    $('status').dataset.tone = 'warn';
    const wanted = img.dataset.src;
    const n = ++pictureRetries;
    setTimeout(() => { if (img.dataset.src === wanted) img.src = `${wanted}&retry=${n}`; },
      Math.min(500 * n, 5000));
  });
  $(id).addEventListener(loaded, () => { pictureRetries = 0; });
}

document.addEventListener('keydown', (e) => {
  // On the strip, Enter and Space open the candidate (the button's own click).
  if ((e.key === 'Enter' || e.key === ' ') && e.target instanceof HTMLButtonElement &&
      e.target.closest('#strip')) return;
  if (e.key === 'Escape' && state.revising && !(e.target instanceof HTMLTextAreaElement)) {
    // Leaves the score as it was and goes back to the candidates still to score.
    state.revising = null;
    state.message = '';
    state.current = null;
    pickCurrent();
    e.preventDefault();
    return render();
  }
  if (!state.session || !state.current || $('stage').hidden) return;
  if (e.target instanceof HTMLTextAreaElement) {
    if (e.key === 'Escape') e.target.blur();
    if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); submit(); }
    return;
  }
  if (e.altKey || e.ctrlKey || e.metaKey) return;
  const criteria = state.session.criteria;
  const k = criteria[state.active];
  if (/^[0-9]$/.test(e.key) && k) {
    const v = e.key === '0' ? 10 : Number(e.key);
    if (v < k.min || v > k.max) return;
    draftOf(state.current.candidate).values[k.name] = v;
    state.active = Math.min(state.active + 1, criteria.length - 1);
    e.preventDefault();
    render();
  } else if (e.key === 'ArrowUp' || e.key === 'ArrowDown') {
    state.active = (state.active + (e.key === 'ArrowDown' ? 1 : criteria.length - 1)) % criteria.length;
    e.preventDefault();
    render();
  } else if (e.key === 'ArrowLeft' || e.key === 'ArrowRight') {
    const n = state.session.views.length;
    state.view = (state.view + (e.key === 'ArrowRight' ? 1 : n - 1)) % n;
    e.preventDefault();
    render();
  } else if (e.key === 'b' || e.key === 'B') {
    nextBeside();
    e.preventDefault();
    render();
  } else if (e.key === 'Enter') {
    e.preventDefault();
    submit();
  }
});

// Tests and curious users can look at what the page holds.
window.odori = { state, connection };
