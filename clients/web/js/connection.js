// One protocol connection to the odori server (docs/PROTOCOL.md) that survives network loss:
// it reconnects with exponential backoff, says hello again, and resumes every session it
// follows from the last event seq it saw, so callers see each event exactly once, in order.

const PROTOCOL_VERSION = 1;

export class ProtocolError extends Error {
  constructor(code, message, field) {
    super(message);
    this.code = code;
    this.field = field;
  }
}

export class Connection {
  /**
   * @param {object} options
   * @param {string} options.token   operator token or invitation token
   * @param {string} [options.url]   the WebSocket URL (default: /ws on this page's host)
   * @param {(welcome: object) => Promise<void>|void} [options.onReady] after every hello
   * @param {(event: object) => void} [options.onEvent] each session event, once, in order
   * @param {(state: string, detail?: string) => void} [options.onState]
   *        'connecting', 'online', 'offline' (will retry) or 'closed' (will not)
   */
  constructor(options) {
    this.options = options;
    this.url = options.url || `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
    this.pending = new Map(); // request id -> {resolve, reject}
    this.nextId = 1;
    this.lastSeq = new Map(); // session -> last seq delivered
    this.retryMs = 500;
    this.stopped = false;
    this.ready = false;
    this.welcome = null;
    this.connect();
  }

  /** Follows a session's events from `afterSeq` (default: what this connection saw last). */
  async follow(session, afterSeq) {
    if (afterSeq !== undefined && !this.lastSeq.has(session)) this.lastSeq.set(session, afterSeq);
    if (!this.lastSeq.has(session)) this.lastSeq.set(session, 0);
    if (this.ready) await this.resume(session);
  }

  /** Sends a request; resolves with its result, rejects with a ProtocolError. */
  request(type, fields = {}) {
    if (!this.ready && type !== 'hello')
      return Promise.reject(new ProtocolError('offline', 'not connected to the server'));
    return this.send(type, fields);
  }

  close() {
    this.stopped = true;
    if (this.ws) this.ws.close(1000);
  }

  // --- internals ---

  send(type, fields) {
    const id = `r${this.nextId++}`;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      try {
        this.ws.send(JSON.stringify({ type, id, ...fields }));
      } catch (e) {
        this.pending.delete(id);
        reject(new ProtocolError('offline', 'not connected to the server'));
      }
    });
  }

  connect() {
    if (this.stopped) return;
    this.setState('connecting');
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (e) {
      this.scheduleRetry();
      return;
    }
    this.ws = ws;
    ws.onopen = () => this.handshake();
    ws.onmessage = (m) => this.receive(m.data);
    ws.onclose = (e) => this.dropped(e);
  }

  async handshake() {
    try {
      this.welcome = await this.send('hello', {
        protocol: PROTOCOL_VERSION,
        token: this.options.token,
        client: 'odori web',
      });
    } catch (e) {
      // A token that admits no one will not start working by retrying.
      if (e.code === 'unauthorized' || e.code === 'version_unsupported') {
        this.stopped = true;
        this.setState('closed', e.message);
      }
      return;
    }
    this.ready = true;
    this.retryMs = 500;
    try {
      for (const session of this.lastSeq.keys()) await this.resume(session);
      if (this.options.onReady) await this.options.onReady(this.welcome);
      this.setState('online');
    } catch (e) {
      // The connection dropped while catching up; `dropped` schedules the retry.
    }
  }

  async resume(session) {
    for (;;) {
      const r = await this.send('events.resume', { session, after_seq: this.lastSeq.get(session) || 0 });
      if (!r.more) return;
    }
  }

  receive(text) {
    let m;
    try {
      m = JSON.parse(text);
    } catch (e) {
      return;
    }
    if (m.type === 'event') {
      const seen = this.lastSeq.get(m.session) || 0;
      if (m.seq <= seen) return; // already delivered before a reconnect
      this.lastSeq.set(m.session, m.seq);
      if (this.options.onEvent) this.options.onEvent(m);
      return;
    }
    const waiter = m.id != null ? this.pending.get(m.id) : undefined;
    if (!waiter) return;
    this.pending.delete(m.id);
    if (m.type === 'error') waiter.reject(new ProtocolError(m.code, m.message, m.field));
    else if (m.type === 'welcome') waiter.resolve(m);
    else waiter.resolve(m.result);
  }

  dropped(e) {
    this.ready = false;
    for (const { reject } of this.pending.values())
      reject(new ProtocolError('offline', 'the connection to the server was lost'));
    this.pending.clear();
    if (e.code === 1008 || e.code === 1002) {
      // Revoked or refused: say so instead of retrying forever.
      this.stopped = true;
      this.setState('closed', e.reason || 'the server closed this connection');
      return;
    }
    this.scheduleRetry();
  }

  scheduleRetry() {
    if (this.stopped) return;
    this.setState('offline');
    // Exponential backoff with jitter, capped, so a restarted server is not stampeded.
    const wait = Math.min(this.retryMs, 10000) * (0.75 + Math.random() * 0.5);
    this.retryMs = Math.min(this.retryMs * 2, 10000);
    setTimeout(() => this.connect(), wait);
  }

  setState(state, detail) {
    this.state = state;
    if (this.options.onState) this.options.onState(state, detail);
  }
}

/** The token from the page's address: `?token=` (invitation links) or `#token=`. */
export function tokenFromLocation() {
  const query = new URLSearchParams(location.search).get('token');
  if (query) return query;
  const hash = new URLSearchParams(location.hash.replace(/^#/, '')).get('token');
  return hash || '';
}
