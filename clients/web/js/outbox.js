// The evaluator's scores not yet acknowledged by the server, kept in localStorage so that a lost
// connection or a reload never loses one. Tabs with the same link share the storage, so each
// score is an item of its own (`<prefix>.<score_id>`): adding or removing one never rewrites
// another tab's, whatever order the tabs' writes reach the storage in.

export class Outbox {
  /** @param {string} prefix the localStorage key prefix (one per invitation) */
  constructor(prefix) {
    this.prefix = `${prefix}.`;
    this.entries = new Map(); // score_id -> score.submit fields
    this.adoptWholeMap(prefix);
    for (let i = 0; i < localStorage.length; ++i) {
      const key = localStorage.key(i);
      if (!key.startsWith(this.prefix)) continue;
      try {
        const fields = JSON.parse(localStorage.getItem(key));
        this.entries.set(fields.score_id, fields);
      } catch (e) { /* not one of ours: left alone */ }
    }
  }

  get size() {
    return this.entries.size;
  }

  values() {
    return this.entries.values();
  }

  /** Whether a score of `candidate` waits here. */
  holds(candidate) {
    for (const f of this.entries.values()) if (f.candidate === candidate) return true;
    return false;
  }

  add(fields) {
    this.entries.set(fields.score_id, fields);
    localStorage.setItem(this.prefix + fields.score_id, JSON.stringify(fields));
  }

  remove(scoreId) {
    this.entries.delete(scoreId);
    localStorage.removeItem(this.prefix + scoreId);
  }

  // Earlier versions of the page kept the whole outbox under the prefix itself: its scores
  // become items of their own.
  adoptWholeMap(key) {
    const whole = localStorage.getItem(key);
    if (whole === null) return;
    try {
      for (const fields of Object.values(JSON.parse(whole)))
        localStorage.setItem(this.prefix + fields.score_id, JSON.stringify(fields));
    } catch (e) { /* unreadable: nothing to adopt */ }
    localStorage.removeItem(key);
  }
}
