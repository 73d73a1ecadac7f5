// The Vantage HTML view (`vantage export --format html`, docs/html-view.md).
// Reads the JSON in <script id="vantage-data"> and draws it with three.js r111
// (inlined before this script, with its OrbitControls): the room's triangles,
// the rails, the ROI points coloured by n, and each camera's body and
// reduced-FOV frustum. World frame z up, metres. Renders on demand (orbit,
// zoom, clicks), not in a loop, so the page is idle when nothing moves.
//
// For headless checks the page marks <html>: data-ready = cameras drawn (set
// after the first frame), data-camera-pixels = pixels of the body colour in
// that frame, data-errors (set by the page head) = script errors so far.
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('vantage-data').textContent);
  var CAMERA_BODY = 0xe6007e;  // unlit, so drawn pixels have exactly this colour
  var SELECTED_BODY = 0xffd400;
  var ROOM = 0xb9b5ab;
  var RAIL = 0x1f4fbf;
  var NO_N = 0x999999;  // points when coverage was not computed

  // ---- small helpers ------------------------------------------------------
  function el(tag, attrs, text) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    return e;
  }
  function fmt(v, d) { return v === null || v === undefined ? '-' : Number(v).toFixed(d); }
  function v3(a) { return new THREE.Vector3(a[0], a[1], a[2]); }
  // Frustum hues in violet to purple (250 to 330 deg): away from the coverage
  // colours (red, orange, green, teal, blue), two lightnesses alternating.
  function cameraHue(i) {
    var t = (i * 0.618034) % 1;
    return new THREE.Color().setHSL((250 + 80 * t) / 360, 0.8, i % 2 ? 0.6 : 0.4);
  }
  // A label of constant size on screen: `height` is its height over the
  // viewport's (sizeAttenuation off: sprite units are at distance 1, where the
  // 40 deg viewport is 2 tan(20 deg) = 0.73 high).
  function textSprite(text, height, colour) {
    var c = document.createElement('canvas');
    var ctx = c.getContext('2d');
    var px = 48;
    ctx.font = 'bold ' + px + 'px sans-serif';
    var w = Math.ceil(ctx.measureText(text).width) + 16;
    c.width = w;
    c.height = px + 16;
    ctx.font = 'bold ' + px + 'px sans-serif';
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.fillStyle = colour || '#222';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, 8, c.height / 2);
    var tex = new THREE.CanvasTexture(c);
    tex.minFilter = THREE.LinearFilter;
    var s = new THREE.Sprite(new THREE.SpriteMaterial({map: tex, depthTest: false,
                                                       sizeAttenuation: false}));
    var h = 0.73 * height;
    s.scale.set(h * c.width / c.height, h, 1);
    s.renderOrder = 10;
    return s;
  }

  // ---- renderer, scene, view ----------------------------------------------
  var renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  document.body.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f2);
  scene.add(new THREE.AmbientLight(0xffffff, 0.7));
  var sun = new THREE.DirectionalLight(0xffffff, 0.45);
  sun.position.set(-0.4, -0.8, 1.0);
  scene.add(sun);

  // Extent of what is drawn (without the frusta, which reach past the walls).
  var bounds = new THREE.Box3();
  var rv = data.room.vertices;
  for (var i = 0; i < rv.length; i += 3) bounds.expandByPoint(new THREE.Vector3(rv[i], rv[i + 1], rv[i + 2]));
  data.rails.forEach(function (r) { r.vertices.forEach(function (p) { bounds.expandByPoint(v3(p)); }); });
  var xyz = data.roi.xyz;
  for (i = 0; i < xyz.length; i += 3) bounds.expandByPoint(new THREE.Vector3(xyz[i], xyz[i + 1], xyz[i + 2]));
  data.cameras.forEach(function (c) { bounds.expandByPoint(v3(c.position)); });
  if (bounds.isEmpty()) bounds.set(new THREE.Vector3(0, 0, 0), new THREE.Vector3(1, 1, 1));
  bounds.expandByPoint(new THREE.Vector3(bounds.min.x, bounds.min.y, 0));  // the floor
  var centre = bounds.getCenter(new THREE.Vector3());
  var size = bounds.getSize(new THREE.Vector3());
  var diag = Math.max(size.length(), 1.0);
  var bodyM = Math.min(Math.max(diag * 0.03, 0.16), 0.8);  // camera body width, m
  var LABEL = 0.025;  // label height, share of the viewport

  var view = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight,
                                         diag / 500, diag * 20);
  view.up.set(0, 0, 1);  // before the controls: they orbit about view.up
  var controls = new THREE.OrbitControls(view, renderer.domElement);
  controls.screenSpacePanning = true;
  function setView(direction) {
    var d = direction.clone().normalize().multiplyScalar(diag * 1.7);
    view.position.copy(centre).add(d);
    controls.target.copy(centre);
    controls.update();
  }
  var obliqueView = new THREE.Vector3(-0.45, -1.0, 1.05);
  setView(obliqueView);

  // ---- floor grid ---------------------------------------------------------
  var gridSize = Math.ceil(Math.max(size.x, size.y)) + 2;
  var grid = new THREE.GridHelper(gridSize, gridSize, 0xaaaaaa, 0xd6d6d2);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in xz; the floor is xy
  grid.position.set(Math.round(centre.x), Math.round(centre.y), 0);
  scene.add(grid);

  // ---- room: every occluding triangle, as the coverage engine sees them ----
  // The ceiling (horizontal triangles at the room's top) is its own group,
  // hidden at first: seen from above it would hide the room it closes.
  var roomGroup = new THREE.Group(), ceilingGroup = new THREE.Group();
  function addTriangles(group, tris) {
    if (tris.length === 0) return;
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(data.room.vertices, 3));
    g.setIndex(tris);
    var flat = g.toNonIndexed();  // one normal per face: flat shading of boxes
    flat.computeVertexNormals();
    group.add(new THREE.Mesh(flat, new THREE.MeshLambertMaterial({
      color: ROOM, transparent: true, opacity: 0.45, side: THREE.DoubleSide,
      depthWrite: false})));
    group.add(new THREE.LineSegments(new THREE.EdgesGeometry(flat, 25),
      new THREE.LineBasicMaterial({color: 0x4a4740, transparent: true, opacity: 0.8})));
  }
  if (data.room.triangles.length > 0) {
    var zTop = -Infinity;
    for (var zi = 2; zi < rv.length; zi += 3) zTop = Math.max(zTop, rv[zi]);
    var walls = [], ceiling = [], t = data.room.triangles;
    for (var ti = 0; ti < t.length; ti += 3) {
      var top = true;
      for (var c = 0; c < 3; ++c) top = top && Math.abs(rv[3 * t[ti + c] + 2] - zTop) < 1e-6;
      (top ? ceiling : walls).push(t[ti], t[ti + 1], t[ti + 2]);
    }
    addTriangles(roomGroup, walls);
    addTriangles(ceilingGroup, ceiling);
  }
  ceilingGroup.visible = false;
  scene.add(roomGroup);
  scene.add(ceilingGroup);

  // ---- rails ---------------------------------------------------------------
  var railGroup = new THREE.Group();
  data.rails.forEach(function (r) {
    var pts = r.vertices.map(v3);
    railGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                                 new THREE.LineBasicMaterial({color: RAIL})));
    var label = textSprite('rail ' + r.id, LABEL, '#1f4fbf');
    label.position.copy(pts[0]).add(new THREE.Vector3(0, 0, bodyM));
    railGroup.add(label);
  });
  scene.add(railGroup);

  // ---- ROI points ----------------------------------------------------------
  var palette = data.colours.map(function (c) { return new THREE.Color(c.rgb); });
  var nOf = data.roi.n;
  var levels = [];  // the distinct z values (grid levels), for the height filter
  (function () {
    var seen = {};
    for (var i = 2; i < xyz.length; i += 3) {
      var key = xyz[i].toFixed(4);
      if (!seen[key]) { seen[key] = true; levels.push(xyz[i]); }
    }
    levels.sort(function (a, b) { return a - b; });
  })();
  var pointMaterial = new THREE.PointsMaterial({
    size: (data.roi.step_m > 0 ? data.roi.step_m : diag / 100) * 0.5,
    vertexColors: THREE.VertexColors, sizeAttenuation: true});
  var points = new THREE.Points(new THREE.BufferGeometry(), pointMaterial);
  scene.add(points);
  var filter = {level: -1, belowKOnly: false, cameraMask: null};
  function pointColour(i) {
    if (!nOf) return new THREE.Color(NO_N);
    return palette[Math.min(nOf[i], palette.length - 1)];
  }
  function rebuildPoints() {
    var pos = [], col = [];
    var level = filter.level >= 0 ? levels[filter.level] : null;
    var k = data.summary.k;
    for (var i = 0, p = 0; p < xyz.length; ++i, p += 3) {
      if (level !== null && Math.abs(xyz[p + 2] - level) > 1e-4) continue;
      if (filter.belowKOnly && nOf && nOf[i] >= k) continue;
      if (filter.cameraMask && !filter.cameraMask[i]) continue;
      pos.push(xyz[p], xyz[p + 1], xyz[p + 2]);
      var c = pointColour(i);
      col.push(c.r, c.g, c.b);
    }
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
    points.geometry.dispose();
    points.geometry = g;
    return pos.length / 3;
  }

  // ---- cameras ---------------------------------------------------------------
  var bodies = [], frusta = [];
  var NEAR = [0, 1, 2, 3], FAR = [4, 5, 6, 7];
  var FACES_OPACITY = 0.045;  // many frusta overlap: each only a tint
  var FACES = [0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6, 0, 4, 5, 0, 5, 1, 1, 5, 6, 1, 6, 2,
               2, 6, 7, 2, 7, 3, 3, 7, 4, 3, 4, 0];
  data.cameras.forEach(function (c, idx) {
    var basis = new THREE.Matrix4().makeBasis(v3(c.axes[0]), v3(c.axes[1]), v3(c.axes[2]));
    basis.setPosition(v3(c.position));
    // A Kinect-like body: short along the optical axis x, wide along y.
    var body = new THREE.Mesh(new THREE.BoxGeometry(bodyM * 0.45, bodyM, bodyM * 0.3),
                              new THREE.MeshBasicMaterial({color: CAMERA_BODY}));
    body.matrixAutoUpdate = false;
    body.matrix.copy(basis);
    body.userData.camera = idx;
    body.renderOrder = 5;
    scene.add(body);
    bodies.push(body);

    var hue = cameraHue(idx);
    var corners = c.frustum.map(v3);
    var fg = new THREE.BufferGeometry().setFromPoints(corners);
    fg.setIndex(FACES);
    var faces = new THREE.Mesh(fg, new THREE.MeshBasicMaterial({
      color: hue, transparent: true, opacity: FACES_OPACITY, side: THREE.DoubleSide,
      depthWrite: false}));
    var edges = [];
    for (var e = 0; e < 4; ++e) {
      edges.push(corners[NEAR[e]], corners[NEAR[(e + 1) % 4]]);
      edges.push(corners[FAR[e]], corners[FAR[(e + 1) % 4]]);
      edges.push(corners[NEAR[e]], corners[FAR[e]]);
      edges.push(v3(c.position), corners[NEAR[e]]);  // from the lens to the near face
    }
    var lines = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(edges),
      new THREE.LineBasicMaterial({color: hue, transparent: true, opacity: 0.4}));
    var frustum = new THREE.Group();
    frustum.add(faces);
    frustum.add(lines);
    scene.add(frustum);
    frusta.push({group: frustum, faces: faces, lines: lines});

    var label = textSprite(c.id, LABEL, '#' + hue.getHexString());
    label.position.copy(v3(c.position)).add(new THREE.Vector3(0, 0, bodyM * 0.7));
    scene.add(label);
  });

  // ---- panels ----------------------------------------------------------------
  var s = data.summary;
  var header = el('div', {id: 'header', 'class': 'panel'});
  header.appendChild(el('h1', {}, data.title));
  var sub = s.cameras + ' cameras, ' + s.points + ' ROI points';
  if (s.uncovered !== undefined)
    sub += ', ' + s.uncovered + ' uncovered, ' + s.below_k + ' below k=' + s.k +
           ', min n ' + s.min_n + ', mean n ' + fmt(s.mean_n, 2);
  sub += ', occlusion ' + (s.occlusion ? 'on' : 'off');
  header.appendChild(el('div', {'class': 'sub'}, sub));
  if (data.layout) header.appendChild(el('div', {'class': 'sub'}, 'layout ' + data.layout));
  document.body.appendChild(header);

  var legend = el('div', {id: 'legend', 'class': 'panel'});
  legend.appendChild(el('h2', {}, nOf ? 'ROI points: cameras seeing them (n)'
                                      : 'ROI points (coverage not computed)'));
  function swatchRow(colour, label, cls) {
    var row = el('div', {'class': 'row'});
    var sw = el('span', {'class': cls || 'swatch'});
    if (cls === 'line') sw.style.borderTopColor = colour; else sw.style.background = colour;
    row.appendChild(sw);
    row.appendChild(el('span', {}, label));
    legend.appendChild(row);
  }
  if (nOf) {
    var shown = data.colours;
    if (shown.length > 12) {  // long ramps: the ends, k and a few steps between
      var keep = {};
      [0, 1, s.k, shown.length - 1].forEach(function (v) { keep[v] = true; });
      for (var q = 1; q < 4; ++q) keep[Math.round(s.k + q * (shown.length - 1 - s.k) / 4)] = true;
      shown = shown.filter(function (c) { return keep[c.n]; });
    }
    shown.forEach(function (c) { swatchRow(c.rgb, c.label); });
  }
  swatchRow('#e6007e', 'camera body (click one)');
  swatchRow('rgba(150,90,220,0.35)', 'reduced FOV frustum, to the max depth');
  swatchRow('#1f4fbf', 'rail', 'line');
  swatchRow('rgba(185,181,171,0.7)', 'room: walls and obstacles (occluders)');
  document.body.appendChild(legend);

  var info = el('div', {id: 'info', 'class': 'panel'});
  info.appendChild(el('h2', {}, 'Cameras'));
  var list = el('div', {id: 'cameras'});
  var buttons = data.cameras.map(function (c, idx) {
    var b = el('button', {type: 'button'}, c.id);
    b.addEventListener('click', function () { select(selected === idx ? -1 : idx); });
    list.appendChild(b);
    return b;
  });
  info.appendChild(list);
  var details = el('div', {id: 'details'});
  info.appendChild(details);
  var ctl = el('div', {id: 'controls'});
  function checkbox(label, checked, onChange) {
    var l = el('label');
    var box = el('input', {type: 'checkbox'});
    box.checked = checked;
    box.addEventListener('change', function () { onChange(box.checked); render(); });
    l.appendChild(box);
    l.appendChild(document.createTextNode(' ' + label));
    ctl.appendChild(l);
    return box;
  }
  checkbox('room', true, function (on) { roomGroup.visible = on; });
  checkbox('ceiling', false, function (on) { ceilingGroup.visible = on; });
  checkbox('frusta', true, function (on) { frusta.forEach(function (f) { f.group.visible = on; }); });
  checkbox('ROI points', true, function (on) { points.visible = on; });
  checkbox('only points with n < k', false, function (on) { filter.belowKOnly = on; rebuildPoints(); });
  var ownBox = checkbox('only the selected camera\'s points', true, function () { applySelection(); });
  var levelRow = el('label', {}, 'height ');
  var levelSel = el('select');
  levelSel.appendChild(el('option', {value: '-1'}, 'all'));
  levels.forEach(function (z, i) { levelSel.appendChild(el('option', {value: String(i)}, fmt(z, 2) + ' m')); });
  levelSel.addEventListener('change', function () {
    filter.level = parseInt(levelSel.value, 10); rebuildPoints(); render();
  });
  levelRow.appendChild(levelSel);
  ctl.appendChild(levelRow);
  var viewRow = el('div');
  [['oblique', obliqueView], ['top', new THREE.Vector3(0, -0.001, 1)],
   ['front', new THREE.Vector3(0, -1, 0.15)]].forEach(function (v) {
    var b = el('button', {type: 'button'}, v[0] + ' view');
    b.addEventListener('click', function () { setView(v[1]); });
    viewRow.appendChild(b);
  });
  ctl.appendChild(viewRow);
  info.appendChild(ctl);
  info.appendChild(el('div', {'class': 'hint'},
    'Drag: orbit; right-drag or shift-drag: pan; wheel: zoom; click a camera body ' +
    'or its button for its pose and the points it covers.'));
  document.body.appendChild(info);

  // ---- selection -------------------------------------------------------------
  var selected = -1;
  function coverMask(c) {
    if (!c.covers) return null;
    var mask = new Uint8Array(data.roi.count);
    c.covers.forEach(function (run) { mask.fill(1, run[0], run[0] + run[1]); });
    return mask;
  }
  function showDetails(c) {
    details.textContent = '';
    if (!c) {
      details.appendChild(el('div', {'class': 'hint'}, 'No camera selected.'));
      return;
    }
    var t = el('table');
    function row(k, v) {
      var tr = el('tr');
      tr.appendChild(el('td', {}, k));
      tr.appendChild(el('td', {}, v));
      t.appendChild(tr);
    }
    row('id', c.id);
    row('rail', c.rail === null ? '- (free-standing)' : c.rail + ', s = ' + fmt(c.s_m, 3) + ' m');
    row('position', '(' + c.position.map(function (v) { return fmt(v, 3); }).join(', ') + ') m');
    row('yaw', fmt(c.yaw_deg, 2) + ' deg world' +
        (c.yaw_offset_deg !== undefined ? ', ' + fmt(c.yaw_offset_deg, 2) + ' deg from the wall normal' : ''));
    row('pitch', fmt(c.pitch_deg, 2) + ' deg (down)');
    row('roll', fmt(c.roll_deg, 2) + ' deg');
    row('covers', c.covered_points === null ? 'not computed'
        : c.covered_points + ' points (' + fmt(100 * c.covered_points / Math.max(1, data.roi.count), 1) + ' % of the ROI)');
    details.appendChild(t);
  }
  function applySelection() {
    bodies.forEach(function (b, i) {
      b.material.color.setHex(i === selected ? SELECTED_BODY : CAMERA_BODY);
    });
    frusta.forEach(function (f, i) {
      var on = selected < 0 || i === selected;
      f.faces.material.opacity = selected < 0 ? FACES_OPACITY : (on ? 0.1 : 0.015);
      f.lines.material.opacity = selected < 0 ? 0.4 : (on ? 0.9 : 0.1);
    });
    buttons.forEach(function (b, i) { b.className = i === selected ? 'on' : ''; });
    var c = selected >= 0 ? data.cameras[selected] : null;
    filter.cameraMask = c && ownBox.checked ? coverMask(c) : null;
    rebuildPoints();
    showDetails(c);
    render();
  }
  function select(idx) { selected = idx; applySelection(); }
  window.vantageSelect = function (id) {  // for scripts and tests: select by id
    for (var i = 0; i < data.cameras.length; ++i) if (data.cameras[i].id === id) { select(i); return true; }
    return false;
  };

  // Where a camera body is drawn, in client pixels (scripts and tests: a click
  // there selects it); null when the id is unknown.
  window.vantageScreenPosition = function (id) {
    for (var i = 0; i < data.cameras.length; ++i) {
      if (data.cameras[i].id !== id) continue;
      var p = v3(data.cameras[i].position).project(view);
      var r = renderer.domElement.getBoundingClientRect();
      return [r.left + (p.x + 1) / 2 * r.width, r.top + (1 - p.y) / 2 * r.height];
    }
    return null;
  };

  var ray = new THREE.Raycaster();
  var down = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
  renderer.domElement.addEventListener('pointerup', function (e) {
    if (!down || Math.abs(e.clientX - down[0]) + Math.abs(e.clientY - down[1]) > 4) return;
    var r = renderer.domElement.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2((e.clientX - r.left) / r.width * 2 - 1,
                                        -((e.clientY - r.top) / r.height) * 2 + 1), view);
    var hit = ray.intersectObjects(bodies);
    select(hit.length ? hit[0].object.userData.camera : -1);
  });

  // ---- drawing -------------------------------------------------------------------
  function render() { renderer.render(scene, view); }
  controls.addEventListener('change', render);
  window.addEventListener('resize', function () {
    view.aspect = window.innerWidth / window.innerHeight;
    view.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });
  rebuildPoints();
  showDetails(null);
  // view.html#cam=ID opens with that camera selected.
  var wanted = /^#cam=(.+)$/.exec(window.location.hash);
  if (!(wanted && window.vantageSelect(decodeURIComponent(wanted[1])))) render();

  // Pixels of the body colour in the first frame (headless checks).
  var gl = renderer.getContext();
  var w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  var px = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  var body = new THREE.Color(CAMERA_BODY), count = 0;
  var br = Math.round(body.r * 255), bg = Math.round(body.g * 255), bb = Math.round(body.b * 255);
  for (i = 0; i < px.length; i += 4)
    if (Math.abs(px[i] - br) <= 8 && Math.abs(px[i + 1] - bg) <= 8 && Math.abs(px[i + 2] - bb) <= 8) ++count;
  var root = document.documentElement;
  root.setAttribute('data-camera-pixels', String(count));
  root.setAttribute('data-ready', String(bodies.length));
})();
