// Thrustspace's interactive 3-D viewer (render/web_viewer.h): draws each
// <div class="viewer" data-scene="ID" data-src="FILE"> of the page from the scene that FILE
// registered with thrustspace.scene(ID, {...}), with three.js r111 (THREE, THREE.OrbitControls).
// Drag to turn, wheel to zoom, right-drag to pan; the checkboxes show and hide each part.
// Works from a file:// URL: everything comes in through <script> tags, nothing is fetched.
(function () {
  'use strict';
  var scenes = {};
  var errors = [];
  window.addEventListener('error', function (event) {
    errors.push(String(event.message || event));
  });
  window.thrustspace = {
    scene: function (id, data) { scenes[id] = data; }
  };

  function css(c) {
    return 'rgba(' + Math.round(255 * c[0]) + ',' + Math.round(255 * c[1]) + ',' +
           Math.round(255 * c[2]) + ',' + (c.length > 3 ? c[3] : 1) + ')';
  }

  function webglAvailable() {
    try {
      var canvas = document.createElement('canvas');
      return !!(window.WebGLRenderingContext &&
                (canvas.getContext('webgl') || canvas.getContext('experimental-webgl')));
    } catch (e) {
      return false;
    }
  }

  function say(div, state, text) {
    div.setAttribute('data-state', state);
    var p = document.createElement('p');
    p.className = 'viewer-message';
    p.textContent = text;
    div.appendChild(p);
  }

  function meshObject(m) {
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
    if (m.vertex_colours) {
      geometry.setAttribute('color', new THREE.Float32BufferAttribute(m.vertex_colours, 3));
    }
    geometry.setIndex(m.triangles);
    if (!m.smooth) geometry = geometry.toNonIndexed();  // a normal per triangle: flat facets
    geometry.computeVertexNormals();
    var c = m.colour;
    var translucent = c[3] < 1;
    var material = new THREE.MeshLambertMaterial({
      color: m.vertex_colours ? 0xffffff : new THREE.Color(c[0], c[1], c[2]),
      vertexColors: m.vertex_colours ? THREE.VertexColors : THREE.NoColors,
      transparent: translucent,
      opacity: c[3],
      depthWrite: !translucent,
      side: THREE.DoubleSide
    });
    var mesh = new THREE.Mesh(geometry, material);
    mesh.renderOrder = translucent ? 1 : 0;
    return mesh;
  }

  function linesObject(l) {
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(l.points, 3));
    var c = l.colour;
    return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({
      color: new THREE.Color(c[0], c[1], c[2]), transparent: c[3] < 1, opacity: c[3]
    }));
  }

  // The axes through the origin across the bounds, each named with its unit at its + end.
  function axesObject(data, labels) {
    var lo = data.bounds.min, hi = data.bounds.max, points = [];
    for (var k = 0; k < 3; ++k) {
      var a = [0, 0, 0], b = [0, 0, 0];
      a[k] = Math.min(lo[k], 0);
      b[k] = Math.max(hi[k], 0) * 1.08 + (hi[k] <= 0 ? 0.05 * (hi[k] - lo[k]) : 0);
      points.push(a[0], a[1], a[2], b[0], b[1], b[2]);
      labels.push({position: b, text: data.axes.names[k] + ' [' + data.axes.unit + ']',
                   colour: [0.25, 0.25, 0.25, 1], axis: true});
    }
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
    return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({color: 0x555555}));
  }

  function build(div, data) {
    var width = Math.max(200, div.clientWidth || 480);
    var height = Math.round(Math.min(width, 560) * 0.85);
    var stage = document.createElement('div');
    stage.className = 'viewer-stage';
    stage.style.position = 'relative';
    stage.style.width = width + 'px';
    stage.style.height = height + 'px';
    div.appendChild(stage);

    var renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height);
    renderer.setClearColor(0xffffff, 1);
    stage.appendChild(renderer.domElement);

    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var lo = new THREE.Vector3().fromArray(data.bounds.min);
    var hi = new THREE.Vector3().fromArray(data.bounds.max);
    var centre = lo.clone().add(hi).multiplyScalar(0.5);
    var radius = Math.max(hi.clone().sub(lo).length() * 0.5, 1e-9);
    var aspect = width / height;
    var half = radius * 1.15;
    var camera = new THREE.OrthographicCamera(-half * aspect, half * aspect, half, -half,
                                              -100 * radius, 100 * radius);
    var light = new THREE.DirectionalLight(0xffffff, 0.6);
    light.position.set(0.3, 0.5, 1);
    camera.add(light);
    scene.add(camera);

    var groups = {};  // name -> objects it toggles
    function addObject(object, name) {
      scene.add(object);
      if (name) (groups[name] = groups[name] || []).push(object);
    }
    data.meshes.forEach(function (m) { addObject(meshObject(m), m.name); });
    data.lines.forEach(function (l) { addObject(linesObject(l), l.name); });
    var labels = data.labels.slice();
    if (data.axes.show) addObject(axesObject(data, labels), 'axes');

    var tags = labels.map(function (label) {
      var tag = document.createElement('span');
      tag.className = label.axis ? 'viewer-label viewer-axis' : 'viewer-label';
      tag.textContent = label.text;
      tag.style.color = css(label.colour);
      stage.appendChild(tag);
      return {tag: tag, at: new THREE.Vector3().fromArray(label.position), axis: !!label.axis};
    });

    function place(view) {
      var az = view.azimuth_deg * Math.PI / 180, el = view.elevation_deg * Math.PI / 180;
      var dir = new THREE.Vector3(Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az),
                                  Math.sin(el));
      camera.up.set(0, 0, 1);
      if (Math.abs(dir.z) > 0.999) camera.up.set(0, 1, 0);
      camera.position.copy(centre).addScaledVector(dir, 4 * radius);
      camera.zoom = 1;
      camera.lookAt(centre);
      camera.updateProjectionMatrix();
    }
    place(data.view);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    controls.update();

    function draw() {
      renderer.render(scene, camera);
      var showAxes = !groups.axes || groups.axes[0].visible;
      tags.forEach(function (t) {
        var p = t.at.clone().project(camera);
        var x = (p.x + 1) / 2 * width, y = (1 - p.y) / 2 * height;
        var inside = x >= 0 && x <= width && y >= 0 && y <= height;
        t.tag.style.display = inside && (showAxes || !t.axis) ? 'block' : 'none';
        t.tag.style.left = Math.min(x + 3, width - t.tag.offsetWidth) + 'px';
        t.tag.style.top = Math.max(0, y - 8) + 'px';
      });
    }
    controls.addEventListener('change', draw);

    var bar = document.createElement('div');
    bar.className = 'viewer-controls';
    Object.keys(groups).forEach(function (name) {
      var colour = null;
      data.legend.forEach(function (item) { if (item.text === name) colour = item.colour; });
      var label = document.createElement('label');
      var box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.addEventListener('change', function () {
        groups[name].forEach(function (o) { o.visible = box.checked; });
        draw();
      });
      label.appendChild(box);
      if (colour) {
        var swatch = document.createElement('span');
        swatch.className = 'viewer-swatch';
        swatch.style.background = css([colour[0], colour[1], colour[2], 1]);
        label.appendChild(swatch);
      }
      label.appendChild(document.createTextNode(name));
      bar.appendChild(label);
    });
    var reset = document.createElement('button');
    reset.type = 'button';
    reset.textContent = 'reset view';
    reset.addEventListener('click', function () {
      place(data.view);
      controls.target.copy(centre);
      controls.update();
      draw();
    });
    bar.appendChild(reset);
    div.appendChild(bar);

    draw();
    var rect = renderer.domElement.getBoundingClientRect();
    div.setAttribute('data-rect', [Math.round(rect.left + window.scrollX),
                                   Math.round(rect.top + window.scrollY),
                                   Math.round(rect.width), Math.round(rect.height)].join(','));
    div.setAttribute('data-state', 'drawn');
  }

  window.addEventListener('load', function () {
    var divs = document.querySelectorAll('div.viewer[data-scene]');
    var webgl = webglAvailable(), drawn = 0;
    for (var i = 0; i < divs.length; ++i) {
      var div = divs[i], id = div.getAttribute('data-scene');
      try {
        if (typeof THREE === 'undefined' || !THREE.OrbitControls) {
          say(div, 'error', 'three.js did not load (three.min.js, OrbitControls.js beside the ' +
                            'page): the figure above is the static view.');
        } else if (!webgl) {
          say(div, 'no-webgl', 'This browser has no WebGL: the figure above is the static view.');
        } else if (!scenes[id]) {
          say(div, 'missing', 'Geometry file ' + div.getAttribute('data-src') +
                              ' is missing: the interactive view cannot be drawn.');
        } else {
          build(div, scenes[id]);
          ++drawn;
        }
      } catch (e) {
        errors.push(String(e));
        say(div, 'error', 'The interactive view failed: ' + e);
      }
    }
    document.body.setAttribute('data-viewers', drawn + '/' + divs.length);
    document.body.setAttribute('data-viewer-errors', errors.join(' | '));
    document.body.setAttribute('data-page-height', document.documentElement.scrollHeight);
  });
})();
