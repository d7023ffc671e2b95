// A skeleton in 3D from its BVH (three.js and its BVHLoader): a cylinder per limb, the camera
// in front of its standing pose; drawn at any time of its motion. The utterance viewer and the
// studio's review page show motion with it.
//
//   const view = new SkeletonView(canvas);  view.show(bvhText);  view.render(seconds);
import * as THREE from "three";
import { BVHLoader } from "three/examples/jsm/loaders/BVHLoader.js";

export class SkeletonView {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color("#f4f4f0");
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.1, 10000);
    this.scene.add(new THREE.HemisphereLight("#ffffff", "#888888", 2.5));
    const sun = new THREE.DirectionalLight("#ffffff", 1.5);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.grid = null;
    this.root = null;
    this.mixer = null;
    this.limbs = [];
    // One unit cylinder and two materials for every limb of every utterance shown.
    this.cylinder = new THREE.CylinderGeometry(1, 1, 1, 8);
    this.body = new THREE.MeshStandardMaterial({ color: "#3b6ea5", roughness: 0.6 });
    this.hand = new THREE.MeshStandardMaterial({ color: "#d2691e", roughness: 0.6 });
  }

  show(bvhText) {
    if (this.root) {
      this.scene.remove(this.root);
      for (const limb of this.limbs) this.scene.remove(limb.mesh);
    }
    const result = new BVHLoader().parse(bvhText);
    this.bones = result.skeleton.bones;
    this.root = this.bones[0];
    this.scene.add(this.root);
    this.mixer = new THREE.AnimationMixer(this.root);
    this.mixer.clipAction(result.clip).play();
    this.duration = result.clip.duration;
    this.fit();
    // A limb per bone that has a parent: a cylinder laid between the two joints each frame
    // (three.js draws lines one pixel wide whatever their width).
    const radius = this.height / 90;
    this.limbs = [];
    for (const bone of this.bones) {
      if (!bone.parent || !bone.parent.isBone) continue;
      const onHand = /hand|finger|thumb|wrist/i.test(bone.name + bone.parent.name);
      const mesh = new THREE.Mesh(this.cylinder, onHand ? this.hand : this.body);
      mesh.scale.set(radius, 1, radius);
      this.scene.add(mesh);
      this.limbs.push({ bone, mesh });
    }
  }

  placeLimbs() {
    this.root.updateMatrixWorld(true);
    const a = new THREE.Vector3(), b = new THREE.Vector3(), up = new THREE.Vector3(0, 1, 0);
    for (const { bone, mesh } of this.limbs) {
      bone.parent.getWorldPosition(a);
      bone.getWorldPosition(b);
      const length = a.distanceTo(b);
      mesh.visible = length > 1e-6;
      if (!mesh.visible) continue;
      mesh.position.copy(a).add(b).multiplyScalar(0.5);
      mesh.scale.y = length;
      mesh.quaternion.setFromUnitVectors(up, b.sub(a).normalize());
    }
  }

  // The camera in front of the skeleton's standing pose, the whole body in view.
  fit() {
    this.mixer.setTime(0);
    this.root.updateMatrixWorld(true);
    const box = new THREE.Box3();
    const p = new THREE.Vector3();
    for (const b of this.bones) box.expandByPoint(b.getWorldPosition(p));
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    const height = Math.max(size.y, size.x, 1e-3);
    this.height = height;
    const distance = (height * 1.5) / (2 * Math.tan((this.camera.fov * Math.PI) / 360));
    this.camera.position.set(centre.x, centre.y + height * 0.05, centre.z + distance);
    this.camera.lookAt(centre);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    if (this.grid) this.scene.remove(this.grid);
    this.grid = new THREE.GridHelper(height, 8, "#bbbbbb", "#dddddd");
    this.grid.position.set(centre.x, box.min.y, centre.z);
    this.scene.add(this.grid);
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / Math.max(h, 1);
      this.camera.updateProjectionMatrix();
    }
  }

  render(time) {
    this.resize();
    if (this.mixer) {
      // Within the clip: past its end the mixer would start it again.
      this.mixer.setTime(Math.min(Math.max(0, time), Math.max(0, this.duration - 1e-4)));
      this.placeLimbs();
    }
    this.renderer.render(this.scene, this.camera);
  }
}
