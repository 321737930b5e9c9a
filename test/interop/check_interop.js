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
    check(md.get("log_format_version") === "2", "metadata log_format_version");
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
    check(eqBytes(fi.msg.image_rgb8, rgb), `frame_input ${k}: image bytes`);
    check(fi.msg.points.length === f.points.length, `frame_input ${k}: point count`);
    fi.msg.points.forEach((p, i) => {
      const e = f.points[i];
      check(p.x_mm === e[0] && p.y_mm === e[1] && p.z_mm === e[2] && p.u === e[3] && p.v === e[4] && p.label === e[5],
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
    check(im.header.frame_id === "camera", `image ${k}: frame_id`);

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
  });
}

async function checkOutput(dir, expect) {
  const { byTopic, meta } = await openIndexed(path.join(dir, "output.mcap"));
  const frames = expect.frames;
  const n = expect.map_size;
  check(meta.length === 1 && meta[0].metadata.get("log_kind") === "replay_output", "output: metadata log_kind");
  for (const topic of ["/travlearn/costmap", "/travlearn/classified", "/travlearn/stats", "/travlearn/digest"])
    check((byTopic[topic] || []).length === frames.length, `${topic}: ${(byTopic[topic] || []).length} messages`);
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
  await checkInput(dir, expect);
  await checkOutput(dir, expect);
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
