// The twin's state stream: WebSocket <page dir>/ws, text JSON messages.
// Reconnects every RETRY_MS while closed. Only the newest state is kept; the
// render loop picks it up once per frame.

const RETRY_MS = 2000;

/** URL of an endpoint relative to the page (works under any path prefix). */
export function endpoint(rel, protocol) {
  const u = new URL(rel, window.location.href);
  if (protocol) u.protocol = protocol;
  return u.href;
}

export class StateStream {
  /**
   * @param {object} handlers  onState(state), onStatus(status), onReopen()
   */
  constructor({ onState, onStatus, onReopen }) {
    this.onState = onState;
    this.onStatus = onStatus;
    this.onReopen = onReopen;
    this.url = endpoint('ws', window.location.protocol === 'https:' ? 'wss:' : 'ws:');
    this.status = 'connecting';
    this.messages = 0;          // total messages received
    this.rate = 0;              // messages in the last second
    this.badMessages = 0;
    this._countAtTick = 0;
    this._opened = 0;           // how many times the socket opened
    this._ws = null;
    setInterval(() => {
      this.rate = this.messages - this._countAtTick;
      this._countAtTick = this.messages;
    }, 1000);
  }

  start() {
    this._connect();
  }

  _set(status) {
    this.status = status;
    this.onStatus?.(status);
  }

  _connect() {
    this._set('connecting');
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (e) {
      this._set('disconnected');
      setTimeout(() => this._connect(), RETRY_MS);
      return;
    }
    this._ws = ws;
    ws.onopen = () => {
      this._opened++;
      this._set('connected');
      if (this._opened > 1) this.onReopen?.();
    };
    ws.onmessage = (ev) => {
      if (typeof ev.data !== 'string') return;
      let s;
      try {
        s = JSON.parse(ev.data);
      } catch {
        this.badMessages++;
        return;
      }
      if (!s || !Array.isArray(s.q)) {
        this.badMessages++;
        return;
      }
      this.messages++;
      this.onState?.(s);
    };
    ws.onclose = () => {
      this._ws = null;
      this._set('disconnected');
      setTimeout(() => this._connect(), RETRY_MS);
    };
    // an error is always followed by close; nothing to do here
    ws.onerror = () => {};
  }
}
