// The dashboard's Events panel: the recent events of each followed session, kept apart per
// session, with evaluators named as the operator named them (an evaluator's id is a hash).

import { h } from './dom.js';

export class EventLog {
  constructor(limit = 60) {
    this.limit = limit;
    this.bySession = new Map(); // session -> events, newest first
  }

  add(event) {
    const events = this.bySession.get(event.session) || [];
    events.unshift(event);
    events.length = Math.min(events.length, this.limit);
    this.bySession.set(event.session, events);
  }

  /** The events of `session`, newest first. */
  of(session) {
    return this.bySession.get(session) || [];
  }

  /** The panel for `session`; `nameOf(evaluator id)` gives the name to show. */
  panel(session, nameOf) {
    return h('section', { class: 'panel' }, h('h2', {}, 'Events'),
      h('ul', { class: 'log', id: 'events', 'aria-label': `recent events of session ${session}` },
        this.of(session).map((e) => h('li', {}, describe(e, nameOf)))));
  }
}

function describe(e, nameOf) {
  const d = e.data || {};
  return `#${e.seq} ${e.name}` + (d.evaluator ? ` ${nameOf(d.evaluator)}` : '') +
    (d.candidate ? ` ${d.candidate}` : '') +
    (d.generation !== undefined && e.name.startsWith('generation.') ? ` ${d.generation}` : '');
}
