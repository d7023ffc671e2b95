// The analyst's decisions on their way to the studio: each one request, sent in the order
// made. A decision the server could not be reached for is kept — in the page and in the
// browser's storage, so a reload keeps it too — and sent when the server answers again. A
// decision the server refused (400: a value it will not take) is dropped with its reason
// shown; nothing else is ever dropped. Refused for its token (401: a studio restarted with a new
// one), it is kept until the page is loaded again with the new token.

const STORAGE_KEY = "swh-studio-pending";

export class DecisionQueue {
  // `post(decision)` resolves to {ok, status, body}; `onStored(item, decision)` and
  // `onRefused(reason, decision)` report each outcome; `onPending(count)` the queue's length;
  // `onLocked(count)` that the page's token is no longer the studio's.
  constructor({ post, onStored, onRefused, onPending, onLocked, storage = window.localStorage }) {
    this.post = post;
    this.onLocked = onLocked;
    this.onStored = onStored;
    this.onRefused = onRefused;
    this.onPending = onPending;
    this.storage = storage;
    this.pending = JSON.parse(storage.getItem(STORAGE_KEY) || "[]");
    this.sending = false;
    this.retryMs = 250;
  }

  add(decision) {
    this.pending.push(decision);
    this.save();
    this.flush();
  }

  save() {
    this.storage.setItem(STORAGE_KEY, JSON.stringify(this.pending));
    this.onPending(this.pending.length);
  }

  async flush() {
    if (this.sending) return;
    this.sending = true;
    try {
      while (this.pending.length > 0) {
        const decision = this.pending[0];
        let answer;
        try {
          answer = await this.post(decision);
        } catch (unreachable) {
          // The server is away: try again, less often the longer it stays away.
          setTimeout(() => this.flush(), this.retryMs);
          this.retryMs = Math.min(this.retryMs * 2, 4000);
          return;
        }
        this.retryMs = 250;
        if (answer.status === 401) {
          this.onLocked(this.pending.length);
          return;
        }
        if (answer.status >= 500) {
          setTimeout(() => this.flush(), 1000);
          return;
        }
        this.pending.shift();
        this.save();
        if (answer.ok) this.onStored(answer.body.item, decision);
        else this.onRefused(answer.body.error || `refused (${answer.status})`, decision);
      }
    } finally {
      this.sending = false;
    }
  }
}
