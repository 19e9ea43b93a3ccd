// Small DOM helpers shared by the evaluator page and the dashboard.

/** Creates an element: h('button', {class: 'x', onclick: f}, 'text', child, ...). */
export function h(tag, attributes = {}, ...children) {
  const element = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (name.startsWith('on')) element.addEventListener(name.slice(2), value);
    else if (name === 'class') element.className = value;
    else if (value === true) element.setAttribute(name, '');
    else element.setAttribute(name, String(value));
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    element.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return element;
}

/** Replaces an element's children. */
export function fill(element, ...children) {
  element.replaceChildren();
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    element.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
}

/** An image URL that carries the token, since <img> cannot send an Authorization header. */
export function withToken(url, token, extra = {}) {
  const u = new URL(url, location.href);
  u.searchParams.set('token', token);
  for (const [k, v] of Object.entries(extra)) if (v) u.searchParams.set(k, v);
  return u.pathname + u.search;
}

/** Shows a connection state in a status element (role=status, so screen readers hear it):
 *  'connecting', 'online', 'offline', 'closed' or 'signed-out' (no token), with `detail`. */
export function showConnection(element, state, detail) {
  const text = {
    connecting: 'Connecting…',
    online: 'Online',
    offline: 'Offline — reconnecting. Nothing you entered is lost.',
    closed: `Disconnected: ${detail || 'the server closed the connection'}`,
    'signed-out': `Not connected: ${detail}`, // the page has no token to connect with
  }[state];
  element.textContent = text;
  element.dataset.state = state;
}
