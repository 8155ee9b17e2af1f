// osclab's 3-D viewer (docs/view.md). It draws what osclab computed (src/view/ArmView.h): the
// arm's skeleton per frame, the tip's actual and desired paths, the goal frame, the tool's axes,
// a floor grid and the world axes; nothing of the arm's kinematics is derived here. Every
// element <div class="osclab-view"> holds its data in a <script type="application/json">.
//
// One WebGL renderer serves every view of a page (a browser allows only a few WebGL contexts):
// each panel is rendered into it and copied into the view's own 2-D canvas, where the labels
// are written. After each draw a view records what it drew in data- attributes (frame, time,
// pixels, where the tip marker landed), which tests read back with --dump-dom.
//
// URL hash: #t=SECONDS pins every view at that time (paused), for tests and screenshots.
(function () {
    'use strict';

    var RUN_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b',
                      '#e377c2', '#17becf'];
    var TIP_COLOR = '#ff00ff';       // the tip marker: drawn on top, unlit, so tests find it
    var FALLBACK_COLOR = '#e00000';  // path, ring and label while the fallback is active
    var BACKGROUND = '#f4f6f8';
    var renderer = null;

    function pinnedTime() {
        var m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash || '');
        return m ? parseFloat(m[1]) : null;
    }

    function sharedRenderer() {
        if (renderer) return renderer;
        renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
        renderer.setPixelRatio(1);
        renderer.setClearColor(new THREE.Color(BACKGROUND), 1);
        return renderer;
    }

    // A run's colour: its own (the study's, matching its 2-D figures), else the palette's.
    function runColor(run, i) { return run.color || RUN_COLORS[i % RUN_COLORS.length]; }

    function vec(a, i) { return new THREE.Vector3(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }

    // A unit cylinder along +y centred at the origin, placed between two points by each frame.
    var unitCylinder = null;
    function placeBetween(mesh, a, b, radius) {
        var d = new THREE.Vector3().subVectors(b, a);
        var len = d.length();
        mesh.visible = len > 1e-9;
        if (!mesh.visible) return;
        mesh.position.copy(a).addScaledVector(d, 0.5);
        mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.divideScalar(len));
        mesh.scale.set(radius, len, radius);
    }

    function quat(a, i) {  // (w x y z) at 4i
        return new THREE.Quaternion(a[4 * i + 1], a[4 * i + 2], a[4 * i + 3], a[4 * i]);
    }

    // A frame's axes (x red, y green, z blue) as three cylinders, or thin lines for a ghost.
    function Axes(scene, length, radius, opacity) {
        var colors = ['#d62728', '#2ca02c', '#1f57d4'];
        this.parts = colors.map(function (c) {
            var m = new THREE.Mesh(unitCylinder, new THREE.MeshLambertMaterial({
                color: c, transparent: opacity < 1, opacity: opacity}));
            scene.add(m);
            return m;
        });
        this.length = length;
        this.radius = radius;
    }
    Axes.prototype.set = function (origin, q) {
        var self = this;
        [[1, 0, 0], [0, 1, 0], [0, 0, 1]].forEach(function (e, i) {
            var tip = new THREE.Vector3(e[0], e[1], e[2]).applyQuaternion(q)
                          .multiplyScalar(self.length).add(origin);
            placeBetween(self.parts[i], origin, tip, self.radius);
        });
    };

    // One run drawn in a scene: the arm, its tip and desired tip, the paths and the goal frame.
    function RunDrawing(scene, run, color, toolAxes) {
        this.run = run;
        var linkMat = new THREE.MeshLambertMaterial({color: color});
        var jointMat = new THREE.MeshLambertMaterial({color: new THREE.Color(color).multiplyScalar(0.55)});
        var segments = 0;
        run.links.forEach(function (l) { segments = Math.max(segments, l.length / 3 - 1); });
        this.links = [];
        for (var s = 0; s < segments; ++s) {
            this.links.push(new THREE.Mesh(unitCylinder, linkMat));
            scene.add(this.links[s]);
        }
        this.joints = [];
        for (var j = 0; j < run.joints; ++j) {
            this.joints.push(new THREE.Mesh(unitCylinder, jointMat));
            scene.add(this.joints[j]);
        }
        this.tool = new Axes(scene, toolAxes ? 0.15 : 0.1, 0.006, 1);
        this.toolAxes = toolAxes;
        this.tip = new THREE.Mesh(new THREE.SphereBufferGeometry(0.014, 16, 12),
                                  new THREE.MeshBasicMaterial({color: TIP_COLOR, depthTest: false,
                                                                transparent: true, opacity: 1}));
        this.tip.renderOrder = 10;  // last of the transparent objects (drawn after the opaque)
        scene.add(this.tip);
        this.ghost = new THREE.Mesh(new THREE.SphereBufferGeometry(0.024, 16, 12),
                                    new THREE.MeshLambertMaterial({color: color, transparent: true,
                                                                   opacity: 0.35}));
        scene.add(this.ghost);
        this.ghostAxes = new Axes(scene, 0.08, 0.003, 0.35);
        this.ring = new THREE.Mesh(new THREE.TorusBufferGeometry(0.04, 0.006, 8, 32),
                                   new THREE.MeshBasicMaterial({color: FALLBACK_COLOR}));
        scene.add(this.ring);
        this.addPaths(scene, color);
        // The contact force on the tool as an arrow at the contact point, 1 cm per N.
        if (run.force) {
            this.arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(),
                                               0.1, '#e6550d', 0.02, 0.012);
            scene.add(this.arrow);
        }
        if (!run.desired) return;
        // The goal: the last desired pose, fixed.
        var last = run.t.length - 1;
        var goal = new Axes(scene, 0.12, 0.0025, 0.8);
        goal.set(vec(run.tip_d, last), quat(run.quat_d, last));
    }
    RunDrawing.prototype.addPaths = function (scene, color) {
        var run = this.run, n = run.t.length;
        var actual = new THREE.BufferGeometry(), colors = [], base = new THREE.Color(color),
            red = new THREE.Color(FALLBACK_COLOR);
        for (var k = 0; k < n; ++k) {
            var c = run.fallback[k] ? red : base;
            colors.push(c.r, c.g, c.b);
        }
        actual.setAttribute('position', new THREE.Float32BufferAttribute(run.tip, 3));
        actual.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
        scene.add(new THREE.Line(actual, new THREE.LineBasicMaterial({vertexColors: THREE.VertexColors})));
        if (!run.desired) return;
        var desired = new THREE.BufferGeometry();
        desired.setAttribute('position', new THREE.Float32BufferAttribute(run.tip_d, 3));
        var dashed = new THREE.Line(desired, new THREE.LineDashedMaterial({
            color: '#555555', dashSize: 0.01, gapSize: 0.008}));
        dashed.computeLineDistances();
        scene.add(dashed);
    };
    RunDrawing.prototype.frameAt = function (time) {
        var t = this.run.t, lo = 0, hi = t.length - 1;
        if (time >= t[hi]) return hi;
        while (hi - lo > 1) {
            var mid = (lo + hi) >> 1;
            if (t[mid] <= time) lo = mid; else hi = mid;
        }
        return lo;
    };
    RunDrawing.prototype.show = function (k) {
        var run = this.run, pts = run.links[k], i;
        for (i = 0; i < this.links.length; ++i) {
            if (3 * (i + 1) < pts.length) {
                placeBetween(this.links[i], vec(pts, i), vec(pts, i + 1), 0.018);
            } else {
                this.links[i].visible = false;
            }
        }
        for (i = 0; i < this.joints.length; ++i) {
            var o = vec(run.joint_origin[k], i), u = vec(run.joint_axis[k], i);
            placeBetween(this.joints[i], o.clone().addScaledVector(u, -0.045),
                         o.clone().addScaledVector(u, 0.045), 0.032);
        }
        var tip = vec(run.tip, k), tool = vec(run.tool_origin, k);
        this.tool.set(tool, quat(run.quat, k));
        this.tip.position.copy(tip);
        this.ghost.visible = !!run.desired;
        this.ghost.position.copy(vec(run.tip_d, k));
        this.ghostAxes.parts.forEach(function (p) { p.visible = false; });
        if (this.toolAxes && run.desired) this.ghostAxes.set(vec(run.tip_d, k), quat(run.quat_d, k));
        this.ring.visible = !!run.fallback[k];
        this.ring.position.copy(tip);
        if (this.arrow) {
            var f = vec(run.force, k), n = f.length();
            this.arrow.visible = n > 1e-3;
            if (n > 1e-3) {
                this.arrow.position.copy(vec(run.force_at, k));
                this.arrow.setDirection(f.clone().divideScalar(n));
                this.arrow.setLength(Math.min(0.5, 0.01 * n), 0.02, 0.012);
            }
        }
        return k;
    };
    RunDrawing.prototype.setVisible = function (on) {
        this.links.concat(this.joints).forEach(function (m) { m.visible = on && m.visible; });
    };

    function sceneFor(data, extent) {
        var scene = new THREE.Scene();
        scene.add(new THREE.AmbientLight(0xffffff, 0.55));
        var sun = new THREE.DirectionalLight(0xffffff, 0.65);
        sun.position.set(1.5, -2, 3);
        scene.add(sun);
        var size = Math.max(1, Math.ceil(extent * 2 * 5) / 5);
        var grid = new THREE.GridHelper(size, Math.round(size / 0.1), '#8a9099', '#c8ccd2');
        grid.rotation.x = Math.PI / 2;  // GridHelper lies in y = 0; the world here is z up
        grid.position.z = data.floor;
        scene.add(grid);
        scene.add(new THREE.AxesHelper(0.25));
        // A scene's surfaces, translucent: a half-space as a square about its point, a box.
        (data.surfaces || []).forEach(function (f) {
            var mat = new THREE.MeshLambertMaterial({color: '#8d99ae', transparent: true,
                                                     opacity: 0.45, side: THREE.DoubleSide});
            var mesh;
            if (f.kind === 'box') {
                mesh = new THREE.Mesh(new THREE.BoxBufferGeometry(2 * f.half[0], 2 * f.half[1],
                                                                  2 * f.half[2]), mat);
                mesh.position.set(f.center[0], f.center[1], f.center[2]);
                mesh.quaternion.copy(quat(f.quat, 0));
            } else {
                mesh = new THREE.Mesh(new THREE.PlaneBufferGeometry(size / 2, size / 2), mat);
                mesh.position.set(f.point[0], f.point[1], f.point[2]);
                mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1),
                    new THREE.Vector3(f.normal[0], f.normal[1], f.normal[2]));
            }
            scene.add(mesh);
        });
        if (data.floor < -1e-6) {  // a pedestal from the floor to the base
            var post = new THREE.Mesh(unitCylinder, new THREE.MeshLambertMaterial({color: '#9aa0a8'}));
            placeBetween(post, new THREE.Vector3(0, 0, data.floor), new THREE.Vector3(0, 0, 0), 0.05);
            scene.add(post);
        }
        return scene;
    }

    // The box every run's points lie in, for the camera and the grid.
    function bounds(data) {
        var box = new THREE.Box3(new THREE.Vector3(0, 0, data.floor), new THREE.Vector3(0, 0, 0));
        data.runs.forEach(function (r) {
            r.links.forEach(function (l) {
                for (var i = 0; i < l.length / 3; ++i) box.expandByPoint(vec(l, i));
            });
            if (!r.desired) return;
            for (var i = 0; i < r.tip_d.length / 3; ++i) box.expandByPoint(vec(r.tip_d, i));
        });
        return box;
    }

    function el(tag, attrs, parent) {
        var e = document.createElement(tag);
        Object.keys(attrs || {}).forEach(function (k) {
            if (k === 'text') e.textContent = attrs[k]; else e.setAttribute(k, attrs[k]);
        });
        if (parent) parent.appendChild(e);
        return e;
    }

    function View(root, data) {
        this.root = root;
        this.data = data;
        this.speed = 1;
        this.playing = true;
        this.draws = 0;
        // The runs' own times (as gathered): the view runs from the earliest start to the
        // latest end; "duration" is that end time.
        this.start = Infinity;
        this.duration = -Infinity;
        var self = this;
        data.runs.forEach(function (r) {
            self.start = Math.min(self.start, r.t[0]);
            self.duration = Math.max(self.duration, r.t[r.t.length - 1]);
        });
        this.time = this.start;
        var box = bounds(data);
        this.center = box.getCenter(new THREE.Vector3());
        this.extent = box.getSize(new THREE.Vector3()).length();
        this.orbit = {az: -0.9, el: 0.35, dist: 1.25 * this.extent + 0.2, target: this.center.clone()};
        this.layout = data.layout;
        this.buildDom();
        this.buildScenes();
        this.bindMouse();
    }
    View.prototype.buildDom = function () {
        var self = this, data = this.data;
        var bar = el('div', {'class': 'osclab-view-bar'}, this.root);
        this.playButton = el('button', {type: 'button', text: 'Pause'}, bar);
        this.playButton.onclick = function () { self.setPlaying(!self.playing); };
        this.slider = el('input', {type: 'range', min: this.start, max: this.duration, step: 'any',
                                   value: this.start,
                                   style: 'width:45%;vertical-align:middle'}, bar);
        this.slider.oninput = function () {
            self.setPlaying(false);
            self.time = parseFloat(self.slider.value);
            self.draw();
        };
        this.clock = el('span', {style: 'font:12px monospace;margin:0 8px'}, bar);
        var speed = el('select', {title: 'speed'}, bar);
        [0.1, 0.25, 0.5, 1, 2].forEach(function (s) {
            var o = el('option', {value: s, text: s + '\u00d7'}, speed);
            if (s === 1) o.selected = true;
        });
        speed.onchange = function () { self.speed = parseFloat(speed.value); };
        if (data.runs.length > 1) {
            var layout = el('select', {title: 'layout'}, bar);
            [['side', 'side by side'], ['overlay', 'overlaid']].forEach(function (l) {
                var o = el('option', {value: l[0], text: l[1]}, layout);
                if (l[0] === self.layout) o.selected = true;
            });
            layout.onchange = function () { self.layout = layout.value; self.buildScenes(); self.draw(); };
        }
        this.strip = el('canvas', {width: 600, height: 6, style: 'display:block;width:45%;margin-left:60px',
                                   title: 'red: the singularity fallback is active in some run'}, this.root);
        var width = Math.min(980, (this.root.clientWidth || 960));
        this.canvas = el('canvas', {width: width, height: 10,
                                    style: 'display:block;border:1px solid #ccd;cursor:grab'}, this.root);
        var legend = el('div', {style: 'font:12px sans-serif;margin:4px 0'}, this.root);
        data.runs.forEach(function (r, i) {
            var s = el('span', {style: 'margin-right:14px'}, legend);
            el('span', {style: 'display:inline-block;width:12px;height:12px;vertical-align:middle;' +
                               'background:' + runColor(r, i)}, s);
            el('span', {text: ' ' + r.label}, s);
        });
        el('div', {text: 'Magenta dot: the tip (drawn over the arm). Faint sphere: the desired tip; ' +
                   'dashed: its path. Solid line: the tip\'s path, red where the singularity ' +
                   'fallback is active (and a red ring at the tip). Large thin axes: the goal frame. ' +
                   'Drag to orbit, right-drag or shift-drag to pan, wheel to zoom.' +
                   (data.floor < 0 ? ' Floor grid: 10 cm squares at z = ' + data.floor + ' m.' : '')},
           legend);
        this.drawStrip();
    };
    View.prototype.drawStrip = function () {
        var ctx = this.strip.getContext('2d'), w = this.strip.width, t0 = this.start,
            T = (this.duration - this.start) || 1;
        ctx.fillStyle = '#dde'; ctx.fillRect(0, 0, w, 6);
        ctx.fillStyle = FALLBACK_COLOR;
        this.data.runs.forEach(function (r) {
            for (var k = 0; k < r.t.length; ++k) {
                if (r.fallback[k]) ctx.fillRect(Math.floor((r.t[k] - t0) / T * w), 0, 2, 6);
            }
        });
    };
    View.prototype.buildScenes = function () {
        var data = this.data, self = this;
        this.panels = [];
        var groups = this.layout === 'overlay' ? [data.runs.map(function (r, i) { return i; })]
                                                : data.runs.map(function (r, i) { return [i]; });
        groups.forEach(function (g) {
            var scene = sceneFor(data, self.extent);
            var drawings = g.map(function (i) {
                return new RunDrawing(scene, data.runs[i], runColor(data.runs[i], i),
                                      data.tool_axes);
            });
            self.panels.push({scene: scene, drawings: drawings,
                              label: g.map(function (i) { return data.runs[i].label; }).join(' + ')});
        });
        var cols = Math.min(this.panels.length, 3), rows = Math.ceil(this.panels.length / cols);
        this.panelW = Math.floor(this.canvas.width / cols);
        this.panelH = Math.floor(this.panelW * (cols === 1 ? 0.6 : 0.8));
        this.cols = cols;
        this.canvas.height = rows * this.panelH;
        this.camera = new THREE.PerspectiveCamera(40, this.panelW / this.panelH, 0.01, 100);
        this.camera.up.set(0, 0, 1);
    };
    View.prototype.bindMouse = function () {
        var self = this, last = null;
        this.canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
        this.canvas.addEventListener('mousedown', function (e) {
            last = {x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey};
        });
        window.addEventListener('mouseup', function () { last = null; });
        window.addEventListener('mousemove', function (e) {
            if (!last) return;
            var dx = e.clientX - last.x, dy = e.clientY - last.y, o = self.orbit;
            if (last.pan) {
                var right = new THREE.Vector3().setFromMatrixColumn(self.camera.matrixWorld, 0);
                var up = new THREE.Vector3().setFromMatrixColumn(self.camera.matrixWorld, 1);
                o.target.addScaledVector(right, -dx * o.dist * 0.0015)
                        .addScaledVector(up, dy * o.dist * 0.0015);
            } else {
                o.az -= dx * 0.01;
                o.el = Math.max(-1.5, Math.min(1.5, o.el + dy * 0.01));
            }
            last.x = e.clientX; last.y = e.clientY;
            self.draw();
        });
        this.canvas.addEventListener('wheel', function (e) {
            e.preventDefault();
            self.orbit.dist *= Math.exp(e.deltaY * 0.001);
            self.draw();
        }, {passive: false});
    };
    View.prototype.setPlaying = function (on) {
        this.playing = on;
        this.playButton.textContent = on ? 'Pause' : 'Play';
    };
    View.prototype.placeCamera = function () {
        var o = this.orbit, c = this.camera;
        c.position.set(o.target.x + o.dist * Math.cos(o.el) * Math.cos(o.az),
                       o.target.y + o.dist * Math.cos(o.el) * Math.sin(o.az),
                       o.target.z + o.dist * Math.sin(o.el));
        c.lookAt(o.target);
        c.updateMatrixWorld();
    };
    // Panels fill rows of this.cols; a last row with fewer is centred (no empty panel).
    View.prototype.panelOrigin = function (p) {
        var row = Math.floor(p / this.cols), n = this.panels.length;
        var inRow = Math.min(this.cols, n - row * this.cols);
        var offset = Math.floor((this.cols - inRow) * this.panelW / 2);
        return {x: offset + (p % this.cols) * this.panelW, y: row * this.panelH};
    };
    // Renders every panel at the current time into the view's canvas, with its labels.
    View.prototype.draw = function (hideArms) {
        var r = sharedRenderer(), ctx = this.canvas.getContext('2d'), self = this;
        var size = r.getSize(new THREE.Vector2());
        if (size.x !== this.panelW || size.y !== this.panelH) r.setSize(this.panelW, this.panelH, false);
        this.placeCamera();
        ctx.fillStyle = BACKGROUND;
        ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
        this.shown = [];
        this.panels.forEach(function (panel, p) {
            var modes = [], fallback = false;
            panel.drawings.forEach(function (d) {
                var k = d.show(d.frameAt(self.time));
                d.setVisible(!hideArms);
                self.shown.push({drawing: d, frame: k, panel: p});
                modes.push(d.run.modes[d.run.mode[k]]);
                fallback = fallback || !!d.run.fallback[k];
            });
            r.render(panel.scene, self.camera);
            var at = self.panelOrigin(p);
            ctx.drawImage(r.domElement, at.x, at.y);
            ctx.strokeStyle = '#ccd';
            ctx.strokeRect(at.x + 0.5, at.y + 0.5, self.panelW - 1, self.panelH - 1);
            ctx.fillStyle = '#222';
            ctx.font = 'bold 13px sans-serif';
            ctx.fillText(panel.label, at.x + 8, at.y + 18);
            ctx.font = '12px monospace';
            ctx.fillText('t = ' + self.time.toFixed(3) + ' s   ' + modes.filter(function (m, i) {
                return modes.indexOf(m) === i; }).join(', '), at.x + 8, at.y + 34);
            if (fallback) {
                ctx.fillStyle = FALLBACK_COLOR;
                ctx.fillText('singularity fallback active', at.x + 8, at.y + 50);
            }
        });
        this.slider.value = this.time;
        this.clock.textContent = this.time.toFixed(2) + ' / ' + this.duration.toFixed(2) + ' s';
        if (!hideArms) {
            this.draws += 1;
            this.root.setAttribute('data-drawn', this.draws);
            this.root.setAttribute('data-time', this.time.toFixed(6));
        }
    };
    // What the last draw put where: the tip markers' world positions, their pixels and colours,
    // and how many pixels the arms cover (the draw against one with the arms hidden).
    View.prototype.record = function () {
        var ctx = this.canvas.getContext('2d'), w = this.canvas.width, h = this.canvas.height;
        var self = this, tips = [], pixels = [], colors = [], frames = [];
        this.draw();
        var withArms = ctx.getImageData(0, 0, w, h).data;
        this.shown.forEach(function (s) {
            var p = s.drawing.tip.position.clone(), at = self.panelOrigin(s.panel);
            tips.push([p.x, p.y, p.z].map(function (v) { return +v.toFixed(6); }));
            frames.push(s.frame);
            var ndc = p.clone().project(self.camera);
            var px = Math.round(at.x + (ndc.x + 1) / 2 * self.panelW),
                py = Math.round(at.y + (1 - ndc.y) / 2 * self.panelH);
            pixels.push([px, py]);
            var i = 4 * (py * w + px);
            colors.push(px >= 0 && py >= 0 && px < w && py < h
                            ? [withArms[i], withArms[i + 1], withArms[i + 2]] : null);
        });
        this.draw(true);
        var without = ctx.getImageData(0, 0, w, h).data, armPixels = 0;
        for (var i = 0; i < withArms.length; i += 4) {
            if (Math.abs(withArms[i] - without[i]) + Math.abs(withArms[i + 1] - without[i + 1]) +
                Math.abs(withArms[i + 2] - without[i + 2]) > 30) ++armPixels;
        }
        this.draw();
        var a = this.root;
        a.setAttribute('data-frames', JSON.stringify(frames));
        a.setAttribute('data-tip', JSON.stringify(tips));
        a.setAttribute('data-tip-pixel', JSON.stringify(pixels));
        a.setAttribute('data-tip-rgb', JSON.stringify(colors));
        a.setAttribute('data-arm-pixels', armPixels);
        a.setAttribute('data-surfaces', (this.data.surfaces || []).length);
        a.setAttribute('data-arrows', this.shown.filter(function (s) {
            return s.drawing.arrow && s.drawing.arrow.visible; }).length);
        a.setAttribute('data-canvas', w + 'x' + h);
    };

    function start() {
        var roots = document.querySelectorAll('.osclab-view'), views = [];
        var pin = pinnedTime();
        if (typeof THREE === 'undefined') throw new Error('three.js did not load');
        unitCylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 16);
        for (var i = 0; i < roots.length; ++i) {
            var script = roots[i].querySelector('script[type="application/json"]');
            var v = new View(roots[i], JSON.parse(script.textContent));
            if (pin !== null) {
                v.setPlaying(false);
                v.time = Math.max(v.start, Math.min(v.duration, pin));
            }
            v.record();
            v.root.setAttribute('data-ready', '1');
            views.push(v);
        }
        document.documentElement.setAttribute('data-views', views.length);
        // One animation loop for the page; a view off screen is not drawn.
        var visible = new Map();
        if ('IntersectionObserver' in window) {
            var io = new IntersectionObserver(function (entries) {
                entries.forEach(function (e) { visible.set(e.target, e.isIntersecting); });
            });
            views.forEach(function (v) { io.observe(v.root); });
        }
        var lastFrame = null;
        function tick(now) {
            var dt = lastFrame === null ? 0 : Math.min(0.1, (now - lastFrame) / 1000);
            lastFrame = now;
            views.forEach(function (v) {
                if (!v.playing || visible.get(v.root) === false) return;
                v.time += dt * v.speed;
                if (v.time > v.duration + 0.75) v.time = v.start;  // a short rest at the end, again
                v.draw();
            });
            window.requestAnimationFrame(tick);
        }
        window.requestAnimationFrame(tick);
    }

    function startOrReport() {
        try {
            start();
        } catch (e) {
            document.documentElement.setAttribute('data-view-error', String(e && e.message || e));
            var roots = document.querySelectorAll('.osclab-view');
            for (var i = 0; i < roots.length; ++i) {
                el('p', {style: 'color:#b00', text: 'The 3-D view cannot be drawn here: ' +
                         (e && e.message || e)}, roots[i]);
            }
            throw e;
        }
    }
    if (document.readyState === 'loading') {
        document.addEventListener('DOMContentLoaded', startOrReport);
    } else {
        startOrReport();
    }
})();
