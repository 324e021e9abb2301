// hexopt report viewer: the machine's link chain moving along each motion, among the task's
// obstacles, drawn with three.js. Everything it needs is in the page; it loads nothing.
(function () {
  "use strict";
  const scene = JSON.parse(document.getElementById("hexopt-scene").textContent);
  const canvas = document.getElementById("scene");
  const playButton = document.getElementById("play");
  const scrub = document.getElementById("scrub");
  const clock = document.getElementById("clock");
  const speed = document.getElementById("speed");

  const duration = Math.max(0, ...scene.motions.map((m) => (m.t.length ? m.t[m.t.length - 1] : 0)));
  scrub.max = String(duration);

  // The frame of motion `m` at time `t`: the sample before it and the fraction to the next.
  function frameAt(m, t) {
    const times = m.t;
    if (times.length === 0) return null;
    if (t <= times[0]) return { k: 0, f: 0 };
    if (t >= times[times.length - 1]) return { k: times.length - 1, f: 0 };
    let lo = 0;
    let hi = times.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid;
      else hi = mid;
    }
    return { k: lo, f: (t - times[lo]) / (times[hi] - times[lo]) };
  }

  function lerp(a, b, f) {
    return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
  }

  // Link points and tip of motion `m` at time `t`.
  function poseAt(m, t) {
    const at = frameAt(m, t);
    if (at === null) return null;
    const next = Math.min(at.k + 1, m.t.length - 1);
    return {
      links: m.links[at.k].map((p, i) => lerp(p, m.links[next][i], at.f)),
      tip: lerp(m.tip[at.k], m.tip[next], at.f),
    };
  }

  let renderer = null;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    document.getElementById("no-webgl").hidden = false;
    console.warn("hexopt report: no WebGL (" + e.message + "); the 3-D view is off");
  }

  // The extent the camera frames: the machine over all motions, and the obstacles as far as
  // they lie within a quarter of the machine's size (at least 2 m) of it, so a wide box of
  // ground does not shrink the machine to a speck.
  const extent = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  function grow(p) {
    for (let i = 0; i < 3; i++) {
      extent.min[i] = Math.min(extent.min[i], p[i]);
      extent.max[i] = Math.max(extent.max[i], p[i]);
    }
  }
  scene.motions.forEach((m) => m.links.forEach((chain) => chain.forEach(grow)));
  if (!isFinite(extent.min[0])) {
    extent.min = [-1, 0, -1];
    extent.max = [1, 1, 1];
  }
  const margin = Math.max(2, 0.25 * Math.max(...extent.max.map((v, i) => v - extent.min[i])));
  const lo = extent.min.map((v) => v - margin);
  const hi = extent.max.map((v) => v + margin);
  const near = (p) => p.map((v, i) => Math.min(Math.max(v, lo[i]), hi[i]));
  scene.obstacles.forEach((o) => {
    const [a, b] =
      o.shape === "box"
        ? [o.min, o.max]
        : [o.center.map((c) => c - o.radius), o.center.map((c) => c + o.radius)];
    if (a.every((v, i) => v <= hi[i]) && b.every((v, i) => v >= lo[i])) {
      grow(near(a));
      grow(near(b));
    }
  });
  const centre = extent.min.map((v, i) => 0.5 * (v + extent.max[i]));
  const size = Math.max(1, ...extent.max.map((v, i) => v - extent.min[i]));
  const reach = Math.max(
    1,
    ...scene.motions.flatMap((m) => m.links.flatMap((chain) => chain.map((p) => Math.hypot(p[0], p[2]))))
  );

  const world = new THREE.Scene();
  world.background = new THREE.Color(0xf4f6f8);
  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 0.05 * size, 50 * size);
  const arms = [];
  let controls = null;

  if (renderer) {
    // The ground at grade, a grid on it, and the swing axis's turntable.
    const groundSize = 4 * size;
    // Cut into 32 × 32 cells: the ground reaches past the camera, and a software rasteriser
    // (Chromium's SwiftShader, at some canvas sizes) mis-interpolated the depth of its two
    // triangles that crossed the camera's plane, drawing the ground over the turntable.
    const ground = new THREE.Mesh(
      new THREE.BoxGeometry(groundSize, 0.02 * size, groundSize, 32, 1, 32),
      new THREE.MeshBasicMaterial({ color: 0xd9dccb })
    );
    // Its top a hair below grade, so a box whose top is at grade does not flicker against it.
    ground.position.set(centre[0], scene.ground - 0.011 * size, centre[2]);
    world.add(ground);
    const grid = new THREE.GridHelper(groundSize, Math.max(1, Math.round(groundSize / 2)), 0xb0b4a0, 0xc4c8b4);
    grid.position.set(centre[0], scene.ground + 0.001 * size, centre[2]);
    world.add(grid);
    const turntable = new THREE.Mesh(
      new THREE.CylinderGeometry(0.12 * reach, 0.12 * reach, 0.04 * reach, 32),
      new THREE.MeshBasicMaterial({ color: 0x555555 })
    );
    turntable.position.set(0, scene.ground + 0.02 * reach, 0);
    world.add(turntable);

    // The obstacles: translucent bodies with their edges.
    scene.obstacles.forEach((o) => {
      let geometry;
      const at = new THREE.Vector3();
      if (o.shape === "box") {
        geometry = new THREE.BoxGeometry(o.max[0] - o.min[0], o.max[1] - o.min[1], o.max[2] - o.min[2]);
        at.set(0.5 * (o.min[0] + o.max[0]), 0.5 * (o.min[1] + o.max[1]), 0.5 * (o.min[2] + o.max[2]));
      } else {
        geometry = new THREE.SphereGeometry(o.radius, 32, 16);
        at.set(o.center[0], o.center[1], o.center[2]);
      }
      const body = new THREE.Mesh(
        geometry,
        new THREE.MeshBasicMaterial({ color: 0xd68c28, transparent: true, opacity: 0.45, depthWrite: false })
      );
      body.position.copy(at);
      world.add(body);
      const edges = new THREE.LineSegments(
        new THREE.EdgesGeometry(geometry),
        new THREE.LineBasicMaterial({ color: 0x8a5410 })
      );
      edges.position.copy(at);
      world.add(edges);
    });

    // Each motion: its tip path, and its arm as cylinders between link points with a ball at
    // each joint; the optimized motion solid, the others faded.
    scene.motions.forEach((m, index) => {
      const color = new THREE.Color(m.color);
      const path = new THREE.BufferGeometry();
      path.setAttribute("position", new THREE.Float32BufferAttribute(m.tip.flat(), 3));
      const line = new THREE.Line(path, new THREE.LineBasicMaterial({ color }));
      line.renderOrder = index === 0 ? 1 : 0;
      world.add(line);
      // The others faded and a little thinner, so where they coincide the optimized arm shows.
      const faded = index > 0;
      const material = new THREE.MeshBasicMaterial({ color, transparent: faded, opacity: faded ? 0.4 : 1 });
      const radius = (faded ? 0.8 : 1) * 0.025 * reach;
      const group = new THREE.Group();
      const links = [];
      const joints = [];
      const count = m.links.length ? m.links[0].length : 0;
      for (let i = 0; i + 1 < count; i++) {
        const link = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 16), material);
        links.push(link);
        group.add(link);
      }
      for (let i = 0; i < count; i++) {
        const joint = new THREE.Mesh(new THREE.SphereGeometry(1.5 * radius, 16, 8), material);
        joints.push(joint);
        group.add(joint);
      }
      world.add(group);
      arms.push({ motion: m, group, links, joints, visible: true });
    });


    // Look across the direction of the task's first goal (the dump over the truck), from above.
    const end = scene.focus;
    let across = new THREE.Vector3(end[2], 0, -end[0]);
    if (across.length() < 1e-6) across.set(0, 0, 1);
    across.normalize();
    const target = new THREE.Vector3(centre[0], centre[1], centre[2]);
    const eye = across.multiplyScalar(1.6 * size).add(new THREE.Vector3(0, 0.7 * size, 0)).add(target);
    camera.position.copy(eye);
    camera.lookAt(target);
    controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(target);
    controls.update();
    controls.addEventListener("change", () => draw());
  }

  // The motion checkboxes.
  const list = document.getElementById("motions");
  scene.motions.forEach((m, index) => {
    const label = document.createElement("label");
    const box = document.createElement("input");
    box.type = "checkbox";
    box.checked = true;
    box.dataset.motion = m.name;
    box.addEventListener("change", () => {
      if (arms[index]) arms[index].group.visible = box.checked;
      draw();
    });
    const swatch = document.createElement("span");
    swatch.className = "swatch";
    swatch.style.background = m.color;
    label.append(box, swatch, document.createTextNode(m.label));
    list.append(label);
  });

  let now = 0;
  let playing = false;
  let last = null;

  // Arm `arm` at `pose`: a ball at each link point, a cylinder between each pair.
  const up = new THREE.Vector3(0, 1, 0);
  function place(arm, pose) {
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    const direction = new THREE.Vector3();
    pose.links.forEach((p, i) => arm.joints[i].position.set(p[0], p[1], p[2]));
    arm.links.forEach((link, i) => {
      a.fromArray(pose.links[i]);
      b.fromArray(pose.links[i + 1]);
      direction.subVectors(b, a);
      const length = Math.max(direction.length(), 1e-6);
      link.position.addVectors(a, b).multiplyScalar(0.5);
      link.scale.set(1, length, 1);
      link.quaternion.setFromUnitVectors(up, direction.divideScalar(length));
    });
  }

  function draw() {
    arms.forEach((arm) => {
      const pose = poseAt(arm.motion, now);
      if (pose) place(arm, pose);
    });
    if (renderer) renderer.render(world, camera);
  }

  function seek(t) {
    now = Math.min(Math.max(t, 0), duration);
    scrub.value = String(now);
    clock.textContent = now.toFixed(2) + " s";
    draw();
  }

  function tick(stamp) {
    if (!playing) return;
    if (last !== null) seek(now + ((stamp - last) / 1000) * Number(speed.value));
    last = stamp;
    if (now >= duration) {
      playing = false;
      playButton.textContent = "Play";
      return;
    }
    requestAnimationFrame(tick);
  }

  playButton.addEventListener("click", () => {
    playing = !playing;
    playButton.textContent = playing ? "Pause" : "Play";
    if (playing) {
      if (now >= duration) seek(0);
      last = null;
      requestAnimationFrame(tick);
    }
  });
  scrub.addEventListener("input", () => seek(Number(scrub.value)));
  // Space plays or pauses; the arrows step a tenth of a second; Home and End jump to the ends.
  document.addEventListener("keydown", (event) => {
    if (event.target instanceof HTMLInputElement || event.target instanceof HTMLSelectElement) return;
    const keys = {
      " ": () => playButton.click(),
      ArrowLeft: () => seek(now - 0.1),
      ArrowRight: () => seek(now + 0.1),
      Home: () => seek(0),
      End: () => seek(duration),
    };
    if (keys[event.key]) {
      event.preventDefault();
      keys[event.key]();
    }
  });

  function resize() {
    if (!renderer) return;
    const width = canvas.clientWidth;
    const height = canvas.clientHeight;
    if (width > 0 && height > 0) {
      renderer.setSize(width, height, false);
      camera.aspect = width / height;
      camera.updateProjectionMatrix();
      draw();
    }
  }
  window.addEventListener("resize", resize);
  resize();
  // `report.html#t=4.5` opens at 4.5 s, `#t=end` at the end.
  const asked = /t=(end|[0-9.]+)/.exec(window.location.hash);
  seek(asked ? (asked[1] === "end" ? duration : Number(asked[1])) : 0);

  // For tests and scripts: seek, read the state, and project a world point onto the canvas.
  window.hexoptReport = {
    duration,
    webgl: renderer !== null,
    seek,
    state() {
      const motions = {};
      scene.motions.forEach((m) => (motions[m.name] = poseAt(m, now)));
      return { t: now, motions };
    },
    project(p) {
      const v = new THREE.Vector3(p[0], p[1], p[2]).project(camera);
      const rect = canvas.getBoundingClientRect();
      return [rect.left + ((v.x + 1) / 2) * rect.width, rect.top + ((1 - v.y) / 2) * rect.height];
    },
    ready: true,
  };
})();
