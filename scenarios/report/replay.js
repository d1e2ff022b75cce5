// robotarena report: the replay of the recorded run on a canvas (no library, offline).
// Data: the JSON beside this script (see robotarena/scenarios/report/replay.py): poses as
// little-endian int16 quadruples (x/q, y/q, theta/headingStep, v/speedStep) per sample and
// robot, contacts per robot as [begin, end, index into others].
(() => {
  const root = document.getElementById('replay');
  if (!root) return;
  const data = JSON.parse(root.querySelector('script.replay-data').textContent);
  const canvas = root.querySelector('canvas');
  const ctx = canvas.getContext('2d');
  const slider = root.querySelector('input[name="time"]');
  const button = root.querySelector('button[name="play"]');
  const speed = root.querySelector('select[name="speed"]');
  const clock = root.querySelector('.clock');
  const tip = root.querySelector('.tip');
  const robots = data.robots, times = data.t, N = robots.length, T = times.length;
  const raw = atob(data.pose);
  const view = new DataView(Uint8Array.from(raw, c => c.charCodeAt(0)).buffer);
  const pose = new Float32Array(T * N * 4);  // x, y (m), theta (rad), v (m/s); x NaN: absent
  for (let i = 0; i < T * N; i++) {
    const x = view.getInt16(8 * i, true);
    pose[4 * i] = x === data.missing ? NaN : x * data.q;
    pose[4 * i + 1] = view.getInt16(8 * i + 2, true) * data.q;
    pose[4 * i + 2] = view.getInt16(8 * i + 4, true) * data.headingStep;
    pose[4 * i + 3] = view.getInt16(8 * i + 6, true) * data.speedStep;
  }
  const [W, H] = data.arena;
  const width = Math.min(1000, Math.max(320, root.parentElement.clientWidth || 900));
  const pad = 8, scale = Math.min((width - 2 * pad) / W, (700 - 2 * pad) / H);
  canvas.width = Math.round(W * scale + 2 * pad);
  canvas.height = Math.round(H * scale + 2 * pad);
  const px = x => pad + x * scale, py = y => canvas.height - pad - y * scale;
  slider.max = String(T - 1);
  let t = times[0], playing = false, last = null, highlight = -1, hover = -1;

  const at = time => {  // sample index at or before time, and the fraction to the next
    let lo = 0, hi = T - 1;
    if (time <= times[0]) return [0, 0];
    if (time >= times[T - 1]) return [T - 1, 0];
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (times[mid] <= time) lo = mid; else hi = mid; }
    return [lo, (time - times[lo]) / (times[hi] - times[lo])];
  };
  const state = (j, time) => {  // [x, y, theta, v] of robot j at time (interpolated)
    const [k, f] = at(time), a = 4 * (k * N + j);
    if (f === 0 || k === T - 1) return [pose[a], pose[a + 1], pose[a + 2], pose[a + 3]];
    const b = a + 4 * N;
    if (Number.isNaN(pose[b])) return [pose[a], pose[a + 1], pose[a + 2], pose[a + 3]];
    let dth = pose[b + 2] - pose[a + 2];
    dth -= 2 * Math.PI * Math.round(dth / (2 * Math.PI));
    return [pose[a] + f * (pose[b] - pose[a]), pose[a + 1] + f * (pose[b + 1] - pose[a + 1]),
            pose[a + 2] + f * dth, pose[a + 3] + f * (pose[b + 3] - pose[a + 3])];
  };
  const touching = (j, time) => data.contacts[j]
    .filter(c => c[0] <= time + 1e-9 && c[1] >= time - 1e-9).map(c => data.others[c[2]]);
  const statusAt = (j, time) => time + 1e-9 >= robots[j].final ? robots[j].status : 'under way';

  const drawObstacles = () => {
    ctx.fillStyle = '#9e9e9e'; ctx.strokeStyle = '#9e9e9e';
    for (const o of data.obstacles) {
      ctx.beginPath();
      if (o.poly) {
        o.poly.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
        ctx.closePath(); ctx.fill();
      } else if (o.circle) {
        ctx.arc(px(o.circle[0]), py(o.circle[1]), o.r * scale, 0, 2 * Math.PI); ctx.fill();
      } else {
        ctx.lineWidth = Math.max(2, 2 * o.r * scale); ctx.lineCap = 'round';
        ctx.moveTo(px(o.segment[0][0]), py(o.segment[0][1]));
        ctx.lineTo(px(o.segment[1][0]), py(o.segment[1][1])); ctx.stroke();
      }
    }
  };
  const drawPath = j => {  // planned waypoints, dotted, each a small ring
    const path = robots[j].path;
    if (!path.length) return;
    ctx.save(); ctx.setLineDash([3, 4]); ctx.strokeStyle = robots[j].color; ctx.lineWidth = 1.2;
    ctx.beginPath();
    const x0 = pose[4 * j], y0 = pose[4 * j + 1];
    if (!Number.isNaN(x0)) ctx.moveTo(px(x0), py(y0)); else ctx.moveTo(px(path[0][0]), py(path[0][1]));
    path.forEach(([x, y]) => ctx.lineTo(px(x), py(y)));
    ctx.stroke(); ctx.setLineDash([]);
    path.forEach(([x, y]) => { ctx.beginPath(); ctx.arc(px(x), py(y), 4, 0, 2 * Math.PI); ctx.stroke(); });
    ctx.restore();
  };
  const drawTrack = (j, time) => {
    drawPath(j);
    const [k] = at(time);
    ctx.beginPath(); ctx.strokeStyle = robots[j].color; ctx.lineWidth = 2; ctx.globalAlpha = 1;
    let open = false;
    for (let i = 0; i <= k; i++) {
      const x = pose[4 * (i * N + j)], y = pose[4 * (i * N + j) + 1];
      if (Number.isNaN(x)) { open = false; continue; }
      if (open) ctx.lineTo(px(x), py(y)); else { ctx.moveTo(px(x), py(y)); open = true; }
    }
    ctx.stroke();
  };
  const drawRobot = (j, time, ring) => {
    const [x, y, th] = state(j, time);
    if (Number.isNaN(x)) return;
    const r = Math.max(2, robots[j].r * scale);
    ctx.beginPath(); ctx.fillStyle = robots[j].color;
    ctx.arc(px(x), py(y), r, 0, 2 * Math.PI); ctx.fill();
    if (r >= 4) {
      ctx.beginPath(); ctx.strokeStyle = '#ffffff'; ctx.lineWidth = Math.max(1, r / 4);
      const c = Math.cos(th) * robots[j].r, s = Math.sin(th) * robots[j].r;  // heading: a
      ctx.moveTo(px(x + 0.35 * c), py(y + 0.35 * s));  // tick from the centre's edge out
      ctx.lineTo(px(x + c), py(y + s));
      ctx.stroke();
    }
    if (ring) {
      ctx.beginPath(); ctx.strokeStyle = '#111111'; ctx.lineWidth = 2;
      ctx.arc(px(x), py(y), r + 3, 0, 2 * Math.PI); ctx.stroke();
    }
  };
  const draw = () => {
    ctx.globalAlpha = 1;
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.strokeStyle = '#222222'; ctx.lineWidth = 2;
    ctx.strokeRect(px(0), py(H), W * scale, H * scale);
    drawObstacles();
    if (highlight >= 0) drawTrack(highlight, t);
    ctx.globalAlpha = highlight >= 0 ? 0.35 : 1;
    for (let j = 0; j < N; j++) if (j !== highlight) drawRobot(j, t, false);
    ctx.globalAlpha = 1;
    if (highlight >= 0) drawRobot(highlight, t, true);
    if (hover >= 0 && hover !== highlight) drawRobot(hover, t, true);
    clock.textContent = `t = ${t.toFixed(2)} s of ${data.end.toFixed(2)} s`;
    root.dataset.time = String(t);
    showTip();
  };
  let tipAt = null;
  const showTip = () => {
    if (hover < 0 || !tipAt) { tip.hidden = true; return; }
    const [, , , v] = state(hover, t), robot = robots[hover], now = touching(hover, t);
    tip.textContent = '';
    const lines = [`${robot.name} (${robot.group})`, `status: ${statusAt(hover, t)}` +
      (statusAt(hover, t) === 'under way' ? ` (ends ${robot.status})` : ''),
      `speed: ${v.toFixed(2)} m/s`,
      `touching: ${now.length ? now.join(', ') : 'nothing'}`,
      `contacts in the run: ${data.contacts[hover].length}`];
    lines.forEach((line, i) => { if (i) tip.append(document.createElement('br')); tip.append(line); });
    tip.hidden = false;
    tip.style.left = `${Math.min(tipAt[0] + 14, canvas.clientWidth - 160)}px`;
    tip.style.top = `${tipAt[1] + 14}px`;
  };
  const nearest = event => {  // robot under the pointer (within its radius + 4 px)
    const box = canvas.getBoundingClientRect();
    const mx = (event.clientX - box.left) * canvas.width / box.width;
    const my = (event.clientY - box.top) * canvas.height / box.height;
    let best = -1, bestD = Infinity;
    for (let j = 0; j < N; j++) {
      const [x, y] = state(j, t);
      if (Number.isNaN(x)) continue;
      const d = Math.hypot(px(x) - mx, py(y) - my);
      if (d <= Math.max(2, robots[j].r * scale) + 4 && d < bestD) { best = j; bestD = d; }
    }
    return [best, [event.clientX - box.left, event.clientY - box.top]];
  };
  const setTime = time => { t = Math.min(Math.max(time, times[0]), times[T - 1]); slider.value = String(at(t)[0]); draw(); };
  const tick = now => {
    if (!playing) return;
    if (last !== null) t += (now - last) / 1000 * parseFloat(speed.value);
    last = now;
    if (t >= times[T - 1]) { t = times[T - 1]; playing = false; button.textContent = 'play'; }
    slider.value = String(at(t)[0]);
    draw();
    if (playing) requestAnimationFrame(tick);
  };
  const toggle = () => {
    playing = !playing; button.textContent = playing ? 'pause' : 'play'; last = null;
    if (playing) { if (t >= times[T - 1]) t = times[0]; requestAnimationFrame(tick); }
  };
  button.addEventListener('click', toggle);
  canvas.tabIndex = 0;  // keys on the canvas: space plays or pauses, arrows step a sample
  canvas.addEventListener('keydown', e => {
    const [k] = at(t);
    if (e.key === ' ') toggle();
    else if (e.key === 'ArrowRight') setTime(times[Math.min(T - 1, k + 1)]);
    else if (e.key === 'ArrowLeft') setTime(times[Math.max(0, t > times[k] ? k : k - 1)]);
    else return;
    e.preventDefault();
  });
  slider.addEventListener('input', () => setTime(times[parseInt(slider.value, 10)]));
  canvas.addEventListener('mousemove', e => { [hover, tipAt] = nearest(e); draw(); });
  canvas.addEventListener('mouseleave', () => { hover = -1; draw(); });
  canvas.addEventListener('click', e => {
    const [j] = nearest(e); highlight = j === highlight ? -1 : j; draw();
  });
  document.querySelectorAll('#robots tr[data-robot]').forEach(row => {
    row.addEventListener('click', () => {
      const j = robots.findIndex(r => r.name === row.dataset.robot);
      highlight = j === highlight ? -1 : j; draw();
    });
  });
  root.replay = {  // for scripts and tests: where robot j is drawn at the current time
    pixel: j => { const [x, y] = state(j, t); return [px(x), py(y)]; },
    setTime, get highlight() { return highlight; }, get time() { return t; },
  };
  draw();
})();
