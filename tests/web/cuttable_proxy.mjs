// A TCP proxy on loopback that a test can cut: the browser talks to the server through it, and
// the test drops every connection and refuses new ones (a lost network), or first swallows the
// server's replies (an acknowledgement lost after the server committed), then restores it.

import net from 'node:net';

export class CuttableProxy {
  constructor(targetPort) {
    this.targetPort = targetPort;
    this.sockets = new Set();
    this.up = true;
    this.swallowReplies = false;
  }

  async listen() {
    this.server = net.createServer((client) => this.accept(client));
    await new Promise((resolve) => this.server.listen(0, '127.0.0.1', resolve));
    this.port = this.server.address().port;
    return this.port;
  }

  accept(client) {
    if (!this.up) return client.destroy();
    const upstream = net.connect(this.targetPort, '127.0.0.1');
    this.sockets.add(client);
    this.sockets.add(upstream);
    client.on('data', (d) => upstream.write(d));
    upstream.on('data', (d) => {
      if (!this.swallowReplies) client.write(d);
    });
    const end = () => {
      client.destroy();
      upstream.destroy();
      this.sockets.delete(client);
      this.sockets.delete(upstream);
    };
    client.on('close', end);
    upstream.on('close', end);
    client.on('error', end);
    upstream.on('error', end);
  }

  /** From now on the server's bytes are dropped (requests still reach it). */
  swallow() {
    this.swallowReplies = true;
  }

  /** Drops every connection and refuses new ones. */
  cut() {
    this.up = false;
    for (const s of this.sockets) s.destroy();
    this.sockets.clear();
  }

  restore() {
    this.up = true;
    this.swallowReplies = false;
  }

  close() {
    this.cut();
    return new Promise((resolve) => this.server.close(resolve));
  }
}
