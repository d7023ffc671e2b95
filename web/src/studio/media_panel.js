// The review page's media beside its tiers: the camcorder's video (its browser copy) and the
// skeleton (three.js, as the utterance viewer draws it), both shown at the cursor's time, or
// playing with the sound. Each is placed on the take's clock by its sync: a medium's own time is
// (take time − offset_s) × (1 + drift).
import { api } from "./api.js";
import { SkeletonView } from "../skeleton_view.js";

const mediaTime = (placement, takeTime) => (takeTime - placement.offset_s) * (1 + placement.drift);

export class MediaPanel {
  constructor(media) {
    this.video = document.getElementById("video");
    this.videoPlacement = media.video || null;
    this.skeletonPlacement = media.skeleton || null;
    this.skeleton = null;
    this.shownAt = null;
    const note = document.getElementById("media-note");
    const notes = [];
    if (this.videoPlacement) {
      this.video.src = this.videoPlacement.browser;
    } else {
      this.video.hidden = true;
      notes.push("no video placed in this take");
    }
    if (this.skeletonPlacement) {
      try {
        this.skeleton = new SkeletonView(document.getElementById("skeleton"));
        api(`/media/${this.skeletonPlacement.sha256}`)
          .then((r) => r.text())
          .then((bvh) => {
            this.skeleton.show(bvh);
            this.shownAt = null;
            this.loaded = true;
          });
      } catch (e) {
        notes.push(`this browser cannot draw the skeleton (WebGL): ${e.message}`);
      }
    } else {
      document.getElementById("skeleton").hidden = true;
      notes.push("no skeleton in this take (markers only: `swh solve --session`)");
    }
    note.textContent = notes.join("; ");
  }

  // The media at take time `t`; `playing` while the sound plays.
  show(t, playing) {
    if (this.videoPlacement && this.video.readyState > 0) {
      const vt = mediaTime(this.videoPlacement, t);
      const inside = vt >= 0 && vt <= this.video.duration;
      this.video.style.opacity = inside ? 1 : 0.3;
      if (playing && inside) {
        if (this.video.paused) {
          this.video.currentTime = vt;
          this.video.play().catch(() => {});
        } else if (Math.abs(this.video.currentTime - vt) > 0.15) {
          this.video.currentTime = vt;
        }
      } else {
        if (!this.video.paused) this.video.pause();
        if (inside && Math.abs(this.video.currentTime - vt) > 0.02) this.video.currentTime = vt;
      }
    }
    if (this.skeleton && this.loaded && this.shownAt !== t) {
      this.skeleton.render(mediaTime(this.skeletonPlacement, t));
      this.shownAt = t;
    }
  }
}
