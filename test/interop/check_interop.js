#!/usr/bin/env node
// Reads the logs our writer produced with the official MCAP TypeScript
// library (@mcap/core) and decodes every message with Foxglove's ROS 2 CDR
// decoder (@foxglove/rosmsg + @foxglove/rosmsg2-serialization), the way
// Foxglove itself opens them. Checks image sizes and pixels, points, poses,
// CAN frames, digests, the cost grid and the classified image against the
// sidecar JSON our test wrote (check_log_replay --write-interop DIR).
//
// usage: node check_interop.js DIR   (DIR holds input.mcap, output.mcap, expect.json)
"use strict";

const fs = require("fs");
const path = require("path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

let failures = 0;
let checks = 0;
function check(cond, what) {
  checks++;
  if (!cond) {
    failures++;
    if (failures <= 30) console.log("FAIL: " + what);
  }
}
function eqBytes(a, b) {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

function readable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => buf.subarray(Number(offset), Number(offset + length)),
  };
}

// Every record, in file order, with every CRC checked (chunks, data section,
// summary): the streamed reader throws on any inconsistency.
function streamAll(buf, name) {
  const r = new McapStreamReader({ validateCrcs: true });
  r.append(buf);
  const counts = {};
  let rec;
  while ((rec = r.nextRecord()) !== undefined) counts[rec.type] = (counts[rec.type] || 0) + 1;
  check(r.done(), `${name}: the stream reader did not reach a complete end`);
  return counts;
}

async function openIndexed(file) {
  const buf = fs.readFileSync(file);
  const counts = streamAll(buf, path.basename(file));
  const reader = await McapIndexedReader.Initialize({ readable: readable(buf) });
  check(reader.header.profile === "ros2", `${file}: profile '${reader.header.profile}'`);
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    check(schema && schema.encoding === "ros2msg", `${ch.topic}: schema encoding`);
    check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding`);
    check(typeof ch.metadata.get("offered_qos_profiles") === "string",
      `${ch.topic}: offered_qos_profiles missing (ros2 profile)`);
    const defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
    decoders.set(id, { topic: ch.topic, schema: schema.name, reader: new MessageReader(defs) });
  }
  const byTopic = {};
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const d = decoders.get(m.channelId);
    const msg = d.reader.readMessage(m.data);
    (byTopic[d.topic] = byTopic[d.topic] || []).push({ rec: m, msg });
  }
  const meta = [];
  for await (const md of reader.readMetadata({ name: "travlearn" })) meta.push(md);
  return { reader, byTopic, meta, counts, decoders };
}

function stampNs(stamp) {
  return BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec);
}

// nav2_costmap_2d's cost translation, written independently of ours.
function nav2(c) {
  if (c === 0) return 0;
  if (c === 253) return 99;
  if (c === 254) return 100;
  if (c === 255) return -1;
  return 1 + Math.floor((97 * (c - 1)) / 251);
}

async function checkInput(dir, expect) {
  const { byTopic, meta } = await openIndexed(path.join(dir, "input.mcap"));
  const frames = expect.frames;
  check(meta.length === 1, `input: ${meta.length} travlearn metadata records`);
  if (meta.length) {
    const md = meta[0].metadata;
    check(md.get("config.image_width") === String(frames[0].width), "metadata config.image_width");
    check(md.get("TL_MAP_SIZE") === String(expect.map_size), "metadata TL_MAP_SIZE");
    check(md.get("log_format_version") === "4", "metadata log_format_version");
  }
  for (const topic of ["/travlearn/frame_input", "/camera/image", "/stereo/points", "/vehicle/pose"])
    check((byTopic[topic] || []).length === frames.length, `${topic}: ${(byTopic[topic] || []).length} messages`);

  frames.forEach((f, k) => {
    const t = BigInt(f.t_ns);
    const rgb = Uint8Array.from(f.rgb);

    const fi = byTopic["/travlearn/frame_input"][k];
    check(fi.rec.sequence === k, `frame_input ${k}: sequence ${fi.rec.sequence}`);
    check(fi.rec.logTime === t, `frame_input ${k}: log time`);
    check(BigInt(fi.msg.t_ns) === t, `frame_input ${k}: t_ns ${fi.msg.t_ns}`);
    check(fi.msg.image_width === f.width && fi.msg.image_height === f.height, `frame_input ${k}: image size`);
    // input.mcap is written raw (codec 0): the bytes as documented in the schema
    check(fi.msg.image_codec === 0 && eqBytes(fi.msg.image_data, rgb), `frame_input ${k}: image bytes`);
    check(fi.msg.n_points === f.points.length && fi.msg.points_codec === 0 &&
      fi.msg.points_data.length === 20 * f.points.length, `frame_input ${k}: point count`);
    const pv = new DataView(fi.msg.points_data.buffer, fi.msg.points_data.byteOffset, fi.msg.points_data.byteLength);
    f.points.forEach((e, i) => {
      const o = 20 * i;
      check(pv.getInt32(o, true) === e[0] && pv.getInt32(o + 4, true) === e[1] && pv.getInt32(o + 8, true) === e[2] &&
        pv.getUint16(o + 12, true) === e[3] && pv.getUint16(o + 14, true) === e[4] && pv.getUint8(o + 16) === e[5],
        `frame_input ${k}: point ${i}`);
    });
    check(fi.msg.pose.x_mm === f.pose[0] && fi.msg.pose.y_mm === f.pose[1] && fi.msg.pose.z_mm === f.pose[2] &&
      fi.msg.pose.heading === f.pose[3] && fi.msg.pose.reserved === f.pose[4], `frame_input ${k}: pose`);
    check(fi.msg.bumps.length === f.bumps.length, `frame_input ${k}: bumps`);
    fi.msg.bumps.forEach((b, i) => check(b.kind === f.bumps[i][0] && b.side === f.bumps[i][1], `frame_input ${k}: bump ${i}`));

    const im = byTopic["/camera/image"][k].msg;
    check(im.width === f.width && im.height === f.height, `image ${k}: ${im.width}x${im.height}`);
    check(im.encoding === "rgb8" && im.step === f.width * 3 && im.is_bigendian === 0, `image ${k}: encoding/step`);
    check(eqBytes(im.data, rgb), `image ${k}: pixels`);
    check(stampNs(im.header.stamp) === t, `image ${k}: stamp`);
    check(im.header.frame_id === "camera_optical", `image ${k}: frame_id`);

    const pc = byTopic["/stereo/points"][k].msg;
    check(pc.width === f.points.length && pc.height === 1, `points ${k}: size`);
    const names = pc.fields.map((x) => x.name).join(",");
    check(names === "x,y,z,u,v,label", `points ${k}: fields ${names}`);
    const dv = new DataView(pc.data.buffer, pc.data.byteOffset, pc.data.byteLength);
    f.points.forEach((e, i) => {
      const o = i * pc.point_step;
      const x = dv.getFloat32(o + pc.fields[0].offset, true);
      const y = dv.getFloat32(o + pc.fields[1].offset, true);
      const z = dv.getFloat32(o + pc.fields[2].offset, true);
      check(x === Math.fround(e[0] / 1000) && y === Math.fround(e[1] / 1000) && z === Math.fround(e[2] / 1000),
        `points ${k}: point ${i} position`);
      check(dv.getUint16(o + pc.fields[3].offset, true) === e[3] && dv.getUint16(o + pc.fields[4].offset, true) === e[4] &&
        dv.getUint8(o + pc.fields[5].offset) === e[5], `points ${k}: point ${i} u/v/label`);
    });

    const ps = byTopic["/vehicle/pose"][k].msg;
    const pos = ps.pose.position, q = ps.pose.orientation;
    check(pos.x === f.pose[0] / 1000 && pos.y === f.pose[1] / 1000 && pos.z === f.pose[2] / 1000, `pose ${k}: position`);
    const yaw = (f.pose[3] / 65536) * 2 * Math.PI;
    check(Math.abs(q.x) < 1e-12 && Math.abs(q.y) < 1e-12, `pose ${k}: rotation about z only`);
    check(Math.abs(q.z * q.z + q.w * q.w - 1) < 1e-9, `pose ${k}: unit quaternion`);
    // within the half-angle's lost bit and the integer sine's precision
    check(Math.abs(2 * Math.atan2(q.z, q.w) - yaw) < 2e-4 ||
      Math.abs(Math.abs(2 * Math.atan2(q.z, q.w) - yaw) - 2 * Math.PI) < 2e-4, `pose ${k}: heading`);
    check(ps.header.frame_id === "map" && stampNs(ps.header.stamp) === t, `pose ${k}: header`);

    if (f.digest) {
      const dg = (byTopic["/travlearn/digest"] || []).find((m) => m.msg.frame === k);
      check(dg !== undefined, `digest ${k}: missing`);
      if (dg) {
        check(BigInt(dg.msg.output_digest) === BigInt("0x" + f.digest[0]) &&
          BigInt(dg.msg.state_digest) === BigInt("0x" + f.digest[1]) && dg.msg.n_models === f.digest[2], `digest ${k}: values`);
      }
    }
  });
  const can = byTopic["/vehicle/bumper_can"] || [];
  const wantCan = frames.flatMap((f) => f.can);
  check(can.length === wantCan.length && wantCan.length > 0, `can: ${can.length} frames, want ${wantCan.length}`);
  can.forEach((c, i) => {
    const e = wantCan[i];
    check(c.msg.id === e.id && c.msg.dlc === e.dlc && c.msg.is_extended === (e.ext === 1) &&
      eqBytes(c.msg.data, Uint8Array.from(e.data)), `can ${i}: fields`);
    check(stampNs(c.msg.header.stamp) === BigInt(e.t_ns), `can ${i}: stamp`);
    check(c.msg.header.frame_id === "base_link", `can ${i}: frame_id`);
  });
  return byTopic;
}

// The schema each output topic must have (what Foxglove and nav2 look for).
const OUTPUT_SCHEMAS = {
  "/tf_static": "tf2_msgs/msg/TFMessage",
  "/tf": "tf2_msgs/msg/TFMessage",
  "/travlearn/camera_info": "sensor_msgs/msg/CameraInfo",
  "/travlearn/costmap": "nav_msgs/msg/OccupancyGrid",
  "/travlearn/costmap_raw": "nav2_msgs/msg/Costmap",
  "/travlearn/confidence": "nav_msgs/msg/OccupancyGrid",
  "/travlearn/confidence_raw": "nav2_msgs/msg/Costmap",
  "/travlearn/classified": "sensor_msgs/msg/Image",
  "/travlearn/class_ids": "sensor_msgs/msg/Image",
  "/travlearn/class_colors": "sensor_msgs/msg/Image",
  "/travlearn/stats": "travlearn_msgs/msg/StepStats",
  "/travlearn/digest": "travlearn_msgs/msg/StepDigest",
  // replay --with-inputs
  "/camera/image": "sensor_msgs/msg/Image",
  "/camera/camera_info": "sensor_msgs/msg/CameraInfo",
  "/stereo/points": "sensor_msgs/msg/PointCloud2",
  "/vehicle/pose": "geometry_msgs/msg/PoseStamped",
  "/vehicle/bumper_can": "can_msgs/msg/Frame",
};

// Quaternion (x, y, z, w) to a 3x3 row-major rotation matrix.
function quatMatrix(q) {
  const { x, y, z, w } = q;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  ];
}
function matMul(a, b) {
  const r = new Array(9).fill(0);
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) r[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return r;
}
function maxDiff(a, b) {
  let d = 0;
  for (let i = 0; i < a.length; i++) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
}
const binRad = (a) => (((a << 16) >> 16) / 65536) * 2 * Math.PI; // signed binary angle

// The TF tree: every child's parent, from /tf_static and /tf.
function tfTree(byTopic) {
  const parent = {};
  for (const topic of ["/tf_static", "/tf"])
    for (const m of byTopic[topic] || [])
      for (const t of m.msg.transforms) {
        check(parent[t.child_frame_id] === undefined || parent[t.child_frame_id] === t.header.frame_id,
          `tf: ${t.child_frame_id} has two parents`);
        parent[t.child_frame_id] = t.header.frame_id;
      }
  return parent;
}
function rootOf(parent, frame) {
  const seen = new Set();
  while (parent[frame] !== undefined && !seen.has(frame)) {
    seen.add(frame);
    frame = parent[frame];
  }
  return frame;
}

function checkFrames(byTopic, decoders, expect, inputs) {
  const frames = expect.frames;
  const cfg = expect.config;
  for (const [, d] of decoders) {
    if (OUTPUT_SCHEMAS[d.topic]) check(d.schema === OUTPUT_SCHEMAS[d.topic], `${d.topic}: schema ${d.schema}`);
  }
  // The TF tree: map -> base_link -> camera -> camera_optical, one root.
  const parent = tfTree(byTopic);
  check(parent.base_link === "map" && parent.camera === "base_link" && parent.camera_optical === "camera",
    `tf: tree ${JSON.stringify(parent)}`);
  const st = byTopic["/tf_static"] || [];
  check(st.length === 1, `/tf_static: ${st.length} messages`);
  if (st.length) {
    check(st[0].rec.logTime === BigInt(frames[0].t_ns), "/tf_static: log time of the first frame");
    const mount = st[0].msg.transforms.find((t) => t.child_frame_id === "camera");
    const optical = st[0].msg.transforms.find((t) => t.child_frame_id === "camera_optical");
    const tr = mount.transform.translation;
    check(tr.x === cfg.cam_forward_mm / 1000 && tr.y === cfg.cam_left_mm / 1000 && tr.z === cfg.cam_height_mm / 1000,
      "/tf_static: camera translation is the mount");
    // R = Ry(pitch) Rx(roll), as the core's ground projection turns a camera ray.
    const p = binRad(cfg.cam_pitch), r = binRad(cfg.cam_roll);
    const ry = [Math.cos(p), 0, Math.sin(p), 0, 1, 0, -Math.sin(p), 0, Math.cos(p)];
    const rx = [1, 0, 0, 0, Math.cos(r), -Math.sin(r), 0, Math.sin(r), Math.cos(r)];
    const d = maxDiff(quatMatrix(mount.transform.rotation), matMul(ry, rx));
    check(d < 1e-4, `/tf_static: camera rotation differs from Ry(pitch) Rx(roll) by ${d}`);
    // Optical axes: z forward (body x), x right (-y), y down (-z).
    check(maxDiff(quatMatrix(optical.transform.rotation), [0, 0, 1, -1, 0, 0, 0, -1, 0]) < 1e-12,
      "/tf_static: camera_optical axes");
    check(optical.transform.translation.x === 0 && optical.transform.translation.z === 0, "/tf_static: optical at the camera");
  }
  frames.forEach((f, k) => {
    const t = BigInt(f.t_ns);
    const tf = byTopic["/tf"][k];
    const b = tf.msg.transforms[0];
    check(tf.msg.transforms.length === 1 && b.header.frame_id === "map" && b.child_frame_id === "base_link" &&
      stampNs(b.header.stamp) === t, `/tf ${k}: map -> base_link at the frame's time`);
    check(b.transform.translation.x === f.pose[0] / 1000 && b.transform.translation.y === f.pose[1] / 1000 &&
      b.transform.translation.z === f.pose[2] / 1000, `/tf ${k}: translation is the pose`);
    const q = b.transform.rotation;
    const yaw = (f.pose[3] / 65536) * 2 * Math.PI;
    const ang = 2 * Math.atan2(q.z, q.w);
    check(Math.abs(q.x) < 1e-12 && Math.abs(q.y) < 1e-12 &&
      Math.abs(Math.atan2(Math.sin(ang - yaw), Math.cos(ang - yaw))) < 2e-4, `/tf ${k}: rotation is the heading`);

    for (const topic of inputs ? ["/travlearn/camera_info", "/camera/camera_info"] : ["/travlearn/camera_info"]) {
      const ci = byTopic[topic][k].msg;
      const fx = cfg.fx_milli / 1000, fy = cfg.fy_milli / 1000;
      const cx = cfg.cx_milli / 1000 - 0.5, cy = cfg.cy_milli / 1000 - 0.5; // ROS pixel centres
      check(ci.width === f.width && ci.height === f.height, `${topic} ${k}: size`);
      check(ci.header.frame_id === "camera_optical" && stampNs(ci.header.stamp) === t, `${topic} ${k}: header`);
      check(maxDiff(Array.from(ci.k), [fx, 0, cx, 0, fy, cy, 0, 0, 1]) === 0, `${topic} ${k}: K ${Array.from(ci.k)}`);
      check(maxDiff(Array.from(ci.p), [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0]) === 0, `${topic} ${k}: P`);
      check(ci.d.length === 5 && ci.d.every((v) => v === 0) && ci.distortion_model === "plumb_bob", `${topic} ${k}: D`);
    }

    const o = f.out;
    const raw = byTopic["/travlearn/costmap_raw"][k].msg;
    check(raw.header.frame_id === "map" && stampNs(raw.header.stamp) === t, `costmap_raw ${k}: header`);
    check(raw.metadata.size_x === expect.map_size && raw.metadata.size_y === expect.map_size &&
      raw.metadata.resolution === Math.fround(expect.cell_mm / 1000), `costmap_raw ${k}: size/resolution`);
    check(raw.metadata.origin.position.x === o.origin[0] / 1000 && raw.metadata.origin.position.y === o.origin[1] / 1000,
      `costmap_raw ${k}: origin`);
    check(eqBytes(raw.data, Uint8Array.from(o.cost)), `costmap_raw ${k}: the costs themselves (0..255)`);

    // Class images: one id per pixel from the window grid, and its colour.
    const ids = byTopic["/travlearn/class_ids"][k].msg, col = byTopic["/travlearn/class_colors"][k].msg;
    check(ids.encoding === "mono8" && ids.step === f.width && ids.width === f.width && ids.height === f.height &&
      ids.header.frame_id === "camera_optical", `class_ids ${k}: encoding/size/frame`);
    check(col.encoding === "rgb8" && col.step === f.width * 3 && col.header.frame_id === "camera_optical",
      `class_colors ${k}: encoding/frame`);
    const colours = { 0: [128, 128, 128], 1: [255, 255, 0], 2: [255, 0, 255], 255: [0, 0, 0] };
    let badId = 0, badCol = 0;
    const seen = new Set();
    for (let y = 0; y < f.height; y++) {
      for (let x = 0; x < f.width; x++) {
        let cls = 255;
        const r = Math.floor((y - o.win_top) / o.window), c = Math.floor(x / o.window);
        if (y >= o.win_top && r < o.win_rows && c < o.win_cols) cls = o.classes[r * o.win_cols + c];
        const i = y * f.width + x;
        if (ids.data[i] !== cls) badId++;
        seen.add(ids.data[i]);
        for (let ch = 0; ch < 3; ch++) if (col.data[i * 3 + ch] !== colours[cls][ch]) badCol++;
      }
    }
    check(badId === 0 && seen.size === 4, `class_ids ${k}: ${badId} pixels differ (classes seen ${[...seen]})`);
    check(badCol === 0, `class_colors ${k}: ${badCol} channel values differ`);
  });
  // Every header names a frame of the tree, whose root is map.
  const frameIds = new Set();
  for (const topic of Object.keys(byTopic))
    for (const m of byTopic[topic]) if (m.msg.header) frameIds.add(m.msg.header.frame_id);
  for (const id of frameIds) check(rootOf(parent, id) === "map", `frame '${id}' is not connected to map by /tf`);
}

// docs/foxglove/travlearn-layout.json: every topic a panel shows is in the
// file with a schema that panel draws, and the followed frame is in the tree.
function checkLayout(byTopic, decoders) {
  const file = path.join(__dirname, "..", "..", "docs", "foxglove", "travlearn-layout.json");
  const layout = JSON.parse(fs.readFileSync(file, "utf8"));
  const schemaOf = {};
  for (const [, d] of decoders) schemaOf[d.topic] = d.schema;
  const drawable3d = new Set(["nav_msgs/msg/OccupancyGrid", "sensor_msgs/msg/PointCloud2", "geometry_msgs/msg/PoseStamped",
    "sensor_msgs/msg/Image"]);
  const parent = tfTree(byTopic);
  let panels = 0, topics = 0;
  const need = (topic, schemas, what) => {
    topics++;
    check(schemaOf[topic] !== undefined, `layout: ${what} topic ${topic} is not in the output file`);
    if (schemaOf[topic] !== undefined) check(schemas.has(schemaOf[topic]), `layout: ${what} ${topic} has schema ${schemaOf[topic]}`);
  };
  const images = new Set(["sensor_msgs/msg/Image"]), infos = new Set(["sensor_msgs/msg/CameraInfo"]);
  for (const [id, cfg] of Object.entries(layout.configById)) {
    panels++;
    if (id.startsWith("3D!")) {
      check(parent[cfg.followTf] !== undefined || cfg.followTf === "map", `layout: followTf ${cfg.followTf} is not a frame`);
      for (const [topic, t] of Object.entries(cfg.topics)) {
        need(topic, drawable3d, "3D");
        if (t.cameraInfoTopic) need(t.cameraInfoTopic, infos, "3D camera info for");
      }
    } else if (id.startsWith("Image!")) {
      need(cfg.imageMode.imageTopic, images, "Image");
      need(cfg.imageMode.calibrationTopic, infos, "Image calibration");
    } else if (id.startsWith("Plot!")) {
      for (const p of cfg.paths) {
        const dot = p.value.indexOf(".");
        const topic = p.value.slice(0, dot), field = p.value.slice(dot + 1);
        topics++;
        const msgs = byTopic[topic] || [];
        check(msgs.length > 0 && msgs[0].msg[field] !== undefined, `layout: plot ${p.value} has no values`);
      }
    } else {
      check(false, `layout: panel ${id} is not checked by this test`);
    }
  }
  const ids = JSON.stringify(layout.layout).match(/[A-Za-z0-9]+![A-Za-z0-9_-]+/g) || [];
  check(ids.length === panels && ids.every((i) => layout.configById[i]), "layout: the tree places every panel once");
  return { panels, topics };
}

// The same frames as a recording writes them (image and points coded where
// that is smaller): the official reader parses them, and what is not coded
// is the same.
async function checkCoded(dir, expect) {
  const { byTopic, meta } = await openIndexed(path.join(dir, "coded.mcap"));
  const frames = expect.frames;
  check(meta.length === 1 && meta[0].metadata.get("log_format_version") === "4", "coded: metadata");
  check(!byTopic["/camera/image"] && !byTopic["/stereo/points"], "coded: no standard copies by default");
  check((byTopic["/vehicle/pose"] || []).length === frames.length, "coded: /vehicle/pose");
  frames.forEach((f, k) => {
    const fi = byTopic["/travlearn/frame_input"][k].msg;
    check(fi.image_codec === 0 || fi.image_codec === 1, `coded ${k}: image_codec ${fi.image_codec}`);
    // (random test points: coding them may not pay, then they stay raw)
    check((fi.points_codec === 0 && fi.points_data.length === 20 * f.points.length) ||
      (fi.points_codec === 1 && fi.points_data.length < 20 * f.points.length), `coded ${k}: points_codec ${fi.points_codec}`);
    check(fi.n_points === f.points.length && BigInt(fi.t_ns) === BigInt(f.t_ns), `coded ${k}: count, time`);
    check(fi.pose.x_mm === f.pose[0] && fi.pose.heading === f.pose[3], `coded ${k}: pose`);
  });
}

async function checkOutput(dir, expect, input) {
  const { byTopic, meta, decoders } = await openIndexed(path.join(dir, "output.mcap"));
  const frames = expect.frames;
  const n = expect.map_size;
  check(meta.length === 1 && meta[0].metadata.get("log_kind") === "replay_output", "output: metadata log_kind");
  for (const topic of ["/tf", "/travlearn/camera_info", "/travlearn/costmap", "/travlearn/costmap_raw",
    "/travlearn/confidence", "/travlearn/confidence_raw", "/travlearn/classified",
    "/travlearn/class_ids", "/travlearn/class_colors", "/travlearn/stats", "/travlearn/digest",
    "/camera/image", "/camera/camera_info", "/stereo/points", "/vehicle/pose"])
    check((byTopic[topic] || []).length === frames.length, `${topic}: ${(byTopic[topic] || []).length} messages`);
  checkFrames(byTopic, decoders, expect, true);
  // --with-inputs: the inputs' standard messages, as in the input log.
  for (const topic of ["/camera/image", "/stereo/points", "/vehicle/pose", "/vehicle/bumper_can"]) {
    const a = byTopic[topic] || [], b = input[topic] || [];
    check(a.length === b.length && a.every((m, i) => eqBytes(m.rec.data, b[i].rec.data)),
      `${topic}: the output file's copy differs from the input log's`);
  }
  const lay = checkLayout(byTopic, decoders);
  console.log(`layout: ${lay.panels} panels, ${lay.topics} topics, all in the output file`);
  frames.forEach((f, k) => {
    const o = f.out;
    const grid = byTopic["/travlearn/costmap"][k].msg;
    check(grid.info.width === n && grid.info.height === n, `costmap ${k}: ${grid.info.width}x${grid.info.height}`);
    check(grid.info.resolution === Math.fround(expect.cell_mm / 1000), `costmap ${k}: resolution ${grid.info.resolution}`);
    check(grid.info.origin.position.x === o.origin[0] / 1000 && grid.info.origin.position.y === o.origin[1] / 1000,
      `costmap ${k}: origin`);
    check(grid.info.origin.orientation.w === 1, `costmap ${k}: origin orientation`);
    check(grid.header.frame_id === "map" && stampNs(grid.header.stamp) === BigInt(f.t_ns), `costmap ${k}: header`);
    check(grid.data.length === n * n, `costmap ${k}: ${grid.data.length} cells`);
    let bad = 0;
    for (let i = 0; i < n * n; i++) if (grid.data[i] !== nav2(o.cost[i])) bad++;
    check(bad === 0, `costmap ${k}: ${bad} cells differ from nav2's translation`);
    const seen = new Set(grid.data);
    check(seen.has(-1) && seen.has(100) && seen.has(0) && seen.has(99), `costmap ${k}: special values present`);

    const im = byTopic["/travlearn/classified"][k].msg;
    check(im.width === f.width && im.height === f.height && im.encoding === "rgb8", `classified ${k}: size/encoding`);
    const tint = [null, [255, 255, 0], [255, 0, 255]]; // unknown, ground yellow, obstacle magenta
    let badPx = 0, tinted = 0;
    for (let y = 0; y < f.height; y++) {
      for (let x = 0; x < f.width; x++) {
        let cls = 0;
        const r = Math.floor((y - o.win_top) / o.window), c = Math.floor(x / o.window);
        if (y >= o.win_top && r < o.win_rows && c < o.win_cols) cls = o.classes[r * o.win_cols + c];
        for (let ch = 0; ch < 3; ch++) {
          const i = (y * f.width + x) * 3 + ch;
          const src = f.rgb[i];
          const want = cls ? Math.floor((src + tint[cls][ch] + 1) / 2) : src;
          if (im.data[i] !== want) badPx++;
        }
        if (cls) tinted++;
      }
    }
    check(badPx === 0 && tinted > 0, `classified ${k}: ${badPx} channel values differ (${tinted} pixels tinted)`);

    const st = byTopic["/travlearn/stats"][k].msg;
    check(st.n_models === o.n_models && st.points_used === o.points_used && st.frame === k, `stats ${k}: values`);
    const dg = byTopic["/travlearn/digest"][k].msg;
    check(BigInt(dg.output_digest) === BigInt("0x" + o.digest[0]) && dg.n_models === o.digest[2], `output digest ${k}`);
  });
}

async function main() {
  const dir = process.argv[2];
  if (!dir) {
    console.log("usage: node check_interop.js DIR");
    process.exit(2);
  }
  const expect = JSON.parse(fs.readFileSync(path.join(dir, "expect.json"), "utf8"));
  const input = await checkInput(dir, expect);
  await checkCoded(dir, expect);
  await checkOutput(dir, expect, input);
  if (failures) {
    console.log(`FAIL: ${failures} of ${checks} checks failed`);
    process.exit(1);
  }
  console.log(`PASS: ${checks} checks: @mcap/core and @foxglove/rosmsg2-serialization read our logs`);
}

main().catch((e) => {
  console.log("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
