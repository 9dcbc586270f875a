"""Watching a replay: an animated GIF (matplotlib and Pillow, no ffmpeg) or one self-contained HTML page.

    >>> from tpot.replay import Replay
    >>> from tpot.replay_view import write_gif, write_html
    >>> rep = Replay.load("game.replay.npz")
    >>> write_html(rep, "game.html")                       # open it in any browser, offline
    >>> write_gif(rep, "kickoff.gif", start=0, end=600)    # cycles [0, 600), every 2nd, 10 frames/s

Both draw the field frame as recorded (teams change ends at half time, as in the match itself); the
pitch comes from the replay's parameters (:func:`pitch_shapes`, one description both renderers draw).
The HTML page holds the frames as base64 little-endian int16 arrays beside a small canvas player:
play/pause (space), step (arrow keys), seek (slider), speed (0.25x to 16x of real time), team colours,
names, score, clock and play mode. ``#frame=N`` in its URL opens it at frame N, ``&speed=4`` at 4x,
``&pause`` paused.
"""

from __future__ import annotations

import base64
import html
import json
import os
from pathlib import Path

import numpy as np

from . import _core
from .replay import Replay

__all__ = ["write_gif", "write_html", "pitch_shapes", "DEFAULT_COLORS", "PITCH_COLORS"]

DEFAULT_COLORS = ("#ffd400", "#e0203c")       # home (yellow), away (red), as soccerwindow2 draws them
PITCH_COLORS = ("#3a8c3a", "#358134")         # the grass's two stripes
_LINE = "#f4f4f4"
_CENTRE_CIRCLE_M = 9.15                       # on the standard 105 m pitch; scaled with the length
_PENALTY_SPOT_M = 11.0
_GOAL_DEPTH_M = 2.0


def pitch_shapes(params: dict) -> list[dict]:
    """The pitch markings in metres, field frame: ``{"kind": "rect" | "line" | "circle" | "spot" | "goal",
    "xy": [...]}`` (rect/goal: x0, y0, x1, y1; line: x0, y0, x1, y1; circle/spot: cx, cy, r)."""
    hl, hw = params["pitch_length"] / 2, params["pitch_width"] / 2
    scale = params["pitch_length"] / 105.0
    pa_l, pa_w = params["penalty_area_length"], params["penalty_area_width"] / 2
    ga_l, ga_w = params["goal_area_length"], params["goal_area_width"] / 2
    gw = params["goal_width"] / 2
    shapes = [{"kind": "rect", "xy": [-hl, -hw, hl, hw]},
              {"kind": "line", "xy": [0.0, -hw, 0.0, hw]},
              {"kind": "circle", "xy": [0.0, 0.0, _CENTRE_CIRCLE_M * scale]},
              {"kind": "spot", "xy": [0.0, 0.0, 0.3]}]
    for s in (-1, 1):
        shapes += [{"kind": "rect", "xy": sorted_rect(s * hl, -pa_w, s * (hl - pa_l), pa_w)},
                   {"kind": "rect", "xy": sorted_rect(s * hl, -ga_w, s * (hl - ga_l), ga_w)},
                   {"kind": "spot", "xy": [s * (hl - _PENALTY_SPOT_M * scale), 0.0, 0.3]},
                   {"kind": "goal", "xy": sorted_rect(s * hl, -gw, s * (hl + _GOAL_DEPTH_M), gw)}]
    return shapes


def sorted_rect(x0, y0, x1, y1) -> list[float]:
    return [float(min(x0, x1)), float(min(y0, y1)), float(max(x0, x1)), float(max(y0, y1))]


def _clock(cycle: int, cycle_ms: float) -> str:
    s = int(cycle * cycle_ms / 1000.0)
    return f"{s // 60:02d}:{s % 60:02d}"


# ---- GIF -----------------------------------------------------------------------------------------

def write_gif(rep: Replay, path: str | os.PathLike, *, start: int = 0, end: int | None = None, every: int = 2,
              fps: float = 10.0, width_px: int = 720, colors: tuple[str, str] = DEFAULT_COLORS) -> Path:
    """Renders frames [start, end) (cycles of the recording), one in `every`, at `fps` frames per second
    (every=2, fps=10: twice real time at 100 ms cycles), `width_px` wide."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle
    from PIL import Image

    path = Path(path)
    frames = rep.frames
    idx = _frame_range(rep, start, end, every)
    p = rep.params
    hl, hw = p["pitch_length"] / 2, p["pitch_width"] / 2
    margin = 4.0
    aspect = (2 * hw + 2 * margin) / (2 * hl + 2 * margin)
    dpi = 100
    fig = plt.figure(figsize=(width_px / dpi, width_px / dpi * aspect + 0.45), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, (width_px * aspect) / (width_px * aspect + 45)))
    ax.set_xlim(-hl - margin, hl + margin)
    ax.set_ylim(-hw - margin, hw + margin)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.patch.set_facecolor("#1f1f1f")
    ax.add_patch(Rectangle((-hl - margin, -hw - margin), 2 * (hl + margin), 2 * (hw + margin),
                           color=PITCH_COLORS[0], zorder=0))
    stripe = 2 * hl / 10
    for k in range(0, 10, 2):
        ax.add_patch(Rectangle((-hl + k * stripe, -hw - margin), stripe, 2 * (hw + margin), color=PITCH_COLORS[1],
                               zorder=0))
    for sh in pitch_shapes(p):
        xy = sh["xy"]
        if sh["kind"] in ("rect", "goal"):
            ax.add_patch(Rectangle((xy[0], xy[1]), xy[2] - xy[0], xy[3] - xy[1], fill=sh["kind"] == "goal",
                                   facecolor="#9a9a9a", edgecolor=_LINE, lw=1.2, zorder=1))
        elif sh["kind"] == "line":
            ax.plot([xy[0], xy[2]], [xy[1], xy[3]], color=_LINE, lw=1.2, zorder=1)
        else:
            ax.add_patch(Circle((xy[0], xy[1]), xy[2], fill=sh["kind"] == "spot", color=_LINE, lw=1.2, zorder=1))
    size = (width_px / 720) ** 2 * 70
    goalies = rep.meta.get("goalies", [0, 0])
    teams = []
    for t in range(2):
        edge = ["black"] * _core.TEAM_SIZE
        widths = [0.8] * _core.TEAM_SIZE
        widths[goalies[t]] = 2.5
        teams.append(ax.scatter([], [], s=size, c=colors[t], edgecolors=edge, linewidths=widths, zorder=3))
    ball = ax.scatter([], [], s=size * 0.45, c="white", edgecolors="black", linewidths=0.8, zorder=4)
    header = fig.text(0.5, 1 - 0.22 / (width_px / dpi * aspect + 0.45), "", ha="center", va="center",
                      color="white", fontsize=12 * width_px / 720, family="monospace")
    names = rep.teams

    def draw(i):
        fr = frames[i]
        pos = fr["pos"].astype(np.float64) / 100.0
        teams[0].set_offsets(pos[:_core.TEAM_SIZE])
        teams[1].set_offsets(pos[_core.TEAM_SIZE:])
        ball.set_offsets(fr["ball"][None].astype(np.float64) / 100.0)
        mode = _core.MODE_NAMES[int(fr["play_mode"])]
        header.set_text(f"{names[0]} {int(fr['score'][0])} - {int(fr['score'][1])} {names[1]}   "
                        f"{_clock(int(fr['cycle']), p['cycle_ms'])}  cycle {int(fr['cycle'])}  {mode}")
        return (*teams, ball, header)

    # Blitting on the Agg canvas: the pitch is drawn once, each frame redraws only players, ball and header.
    for artist in (*teams, ball, header):
        artist.set_animated(True)
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    images, palette = [], None
    for i in idx:
        fig.canvas.restore_region(background)
        for artist in draw(i):
            (ax if artist is not header else fig).draw_artist(artist)
        rgb = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3])
        if palette is None:       # one palette for all frames: fast, and the colours never flicker
            palette = rgb.quantize(colors=64, method=Image.Quantize.MEDIANCUT)
        images.append(rgb.quantize(palette=palette, dither=Image.Dither.NONE))
    plt.close(fig)
    images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0,
                   optimize=False)
    return path


def _frame_range(rep: Replay, start: int, end: int | None, every: int) -> range:
    """Indices of the frames whose cycle is in [start, end), one in `every` (ValueError if none)."""
    if every < 1:
        raise ValueError(f"every must be at least 1, got {every}")
    cycles = rep.frames["cycle"]
    lo = int(np.searchsorted(cycles, start, "left"))
    hi = len(cycles) if end is None else int(np.searchsorted(cycles, end, "left"))
    if hi <= lo:
        stop = "the end" if end is None else end
        raise ValueError(f"no frames in cycles [{start}, {stop}); the recording covers {int(cycles[0])}.."
                         f"{int(cycles[-1])}")
    return range(lo, hi, every)


# ---- HTML ----------------------------------------------------------------------------------------

def _b64(a: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype).tobytes()).decode("ascii")


def replay_payload(rep: Replay, colors: tuple[str, str] = DEFAULT_COLORS) -> dict:
    """What the HTML player reads: facts, pitch shapes and the frames (base64, little-endian int16)."""
    f = rep.frames
    p = rep.params
    return {
        "teams": list(rep.teams), "colors": list(colors), "pitchColors": list(PITCH_COLORS),
        "goalies": rep.meta.get("goalies", [0, 0]), "n": int(len(f)), "cycleMs": p["cycle_ms"],
        "pitch": {"length": p["pitch_length"], "width": p["pitch_width"], "playerSize": p["player_size"],
                  "ballSize": p["ball_size"]},
        "shapes": pitch_shapes(p), "modes": list(_core.MODE_NAMES), "notes": rep.meta.get("notes", {}),
        "cycle": _b64(f["cycle"], "<i4"), "mode": _b64(f["play_mode"], "<i2"), "modeTeam": _b64(f["mode_team"], "<i2"),
        "score": _b64(f["score"], "<i2"), "ball": _b64(f["ball"], "<i2"), "pos": _b64(f["pos"], "<i2"),
        "body": _b64(f["body"], "<i2"),
    }


def write_html(rep: Replay, path: str | os.PathLike, *, colors: tuple[str, str] = DEFAULT_COLORS,
               title: str | None = None) -> Path:
    """One self-contained page (no network, no files beside it) that plays the replay on a canvas."""
    path = Path(path)
    data = json.dumps(replay_payload(rep, colors), separators=(",", ":")).replace("</", "<\\/")
    title = title or f"{rep.teams[0]} {rep.final_score[0]} - {rep.final_score[1]} {rep.teams[1]}"
    page = (_PAGE.replace("@TITLE@", html.escape(title)).replace("@DATA@", data)
            .replace("@HOME@", colors[0]).replace("@AWAY@", colors[1]))
    path.write_text(page, encoding="utf-8")
    return path


_PAGE = r"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>@TITLE@</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
  html, body { margin: 0; background: #1f1f1f; color: #eee; font: 15px/1.3 system-ui, sans-serif; }
  #bar, #controls { display: flex; align-items: center; gap: 12px; padding: 6px 10px; }
  #bar { justify-content: center; font-size: 18px; }
  .sw { display: inline-block; width: 14px; height: 14px; border-radius: 50%; border: 1px solid #000;
        vertical-align: -2px; margin: 0 6px; }
  #score { font-weight: 700; font-variant-numeric: tabular-nums; min-width: 4.5em; text-align: center; }
  #clock, #mode, #frame { font-variant-numeric: tabular-nums; color: #bbb; }
  #seek { flex: 1; }
  canvas { display: block; margin: 0 auto; }
  button { min-width: 4.5em; }
</style></head>
<body>
<div id="bar">
  <span><i class="sw" style="background:@HOME@"></i><b id="name0"></b></span>
  <span id="score">0 - 0</span>
  <span><b id="name1"></b><i class="sw" style="background:@AWAY@"></i></span>
  <span id="clock"></span><span id="mode"></span>
</div>
<canvas id="pitch"></canvas>
<div id="controls">
  <button id="play" title="play / pause (space)">play</button>
  <button id="back" title="one cycle back (left arrow)">&lt;</button>
  <button id="fwd" title="one cycle on (right arrow)">&gt;</button>
  <input id="seek" type="range" min="0" value="0" step="1" title="seek">
  <label>speed <select id="speed">
    <option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option>
    <option value="2">2x</option><option value="4">4x</option><option value="8">8x</option>
    <option value="16">16x</option></select></label>
  <span id="frame"></span>
</div>
<script id="replay-data" type="application/json">@DATA@</script>
<script>
"use strict";
const R = JSON.parse(document.getElementById("replay-data").textContent);
function int16(b64) { const s = atob(b64), u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
  return new Int16Array(u.buffer); }   // little-endian, as every browser's hardware is
function int32(b64) { const s = atob(b64), u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
  return new Int32Array(u.buffer); }
const N = R.n, CYC = int32(R.cycle), MODE = int16(R.mode), MTEAM = int16(R.modeTeam), SCORE = int16(R.score),
      BALL = int16(R.ball), POS = int16(R.pos), BODY = int16(R.body);
const canvas = document.getElementById("pitch"), ctx = canvas.getContext("2d");
const seek = document.getElementById("seek"), playBtn = document.getElementById("play"),
      speedSel = document.getElementById("speed");
document.getElementById("name0").textContent = R.teams[0];
document.getElementById("name1").textContent = R.teams[1];
seek.max = String(N - 1);
const MARGIN = 4, HL = R.pitch.length / 2, HW = R.pitch.width / 2;
let scale = 1, frame = 0, playing = true, acc = 0, last = null;

function layout() {
  const w = Math.max(320, window.innerWidth - 20), h = Math.max(200, window.innerHeight - 110);
  scale = Math.min(w / (2 * (HL + MARGIN)), h / (2 * (HW + MARGIN)));
  canvas.width = Math.round(2 * (HL + MARGIN) * scale);
  canvas.height = Math.round(2 * (HW + MARGIN) * scale);
  draw();
}
const X = x => (x + HL + MARGIN) * scale, Y = y => (HW + MARGIN - y) * scale;   // y up on the pitch

function drawPitch() {
  ctx.fillStyle = R.pitchColors[0];
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = R.pitchColors[1];
  const stripe = 2 * HL / 10;
  for (let k = 0; k < 10; k += 2) ctx.fillRect(X(-HL + k * stripe), 0, stripe * scale, canvas.height);
  ctx.strokeStyle = "#f4f4f4"; ctx.lineWidth = Math.max(2, 0.15 * scale);
  for (const s of R.shapes) {
    const v = s.xy;
    ctx.beginPath();
    if (s.kind === "rect" || s.kind === "goal") {
      ctx.rect(X(v[0]), Y(v[3]), (v[2] - v[0]) * scale, (v[3] - v[1]) * scale);
      if (s.kind === "goal") { ctx.fillStyle = "#9a9a9a"; ctx.fill(); }
    } else if (s.kind === "line") {
      ctx.moveTo(X(v[0]), Y(v[1])); ctx.lineTo(X(v[2]), Y(v[3]));
    } else {
      ctx.arc(X(v[0]), Y(v[1]), v[2] * scale, 0, 2 * Math.PI);
      if (s.kind === "spot") { ctx.fillStyle = "#f4f4f4"; ctx.fill(); }
    }
    ctx.stroke();
  }
}

function draw() {
  const i = frame;
  drawPitch();
  const r = Math.max(4, 1.0 * scale), rb = Math.max(2.5, 0.55 * scale);
  ctx.font = `${Math.round(r * 1.1)}px system-ui, sans-serif`;
  ctx.textAlign = "center"; ctx.textBaseline = "middle";
  for (let k = 0; k < 22; k++) {
    const t = k < 11 ? 0 : 1, u = k % 11, o = (i * 22 + k) * 2;
    const x = X(POS[o] / 100), y = Y(POS[o + 1] / 100), a = BODY[i * 22 + k] * Math.PI / 180;
    ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fillStyle = R.colors[t]; ctx.fill();
    ctx.lineWidth = u === R.goalies[t] ? Math.max(2, r * 0.35) : Math.max(1, r * 0.12);
    ctx.strokeStyle = "#000"; ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + Math.cos(a) * r, y - Math.sin(a) * r);
    ctx.lineWidth = Math.max(1, r * 0.18); ctx.stroke();
    ctx.fillStyle = "#000"; ctx.fillText(String(u + 1), x, y + r * 1.75);
  }
  ctx.beginPath(); ctx.arc(X(BALL[2 * i] / 100), Y(BALL[2 * i + 1] / 100), rb, 0, 2 * Math.PI);
  ctx.fillStyle = "#fff"; ctx.fill(); ctx.lineWidth = 1; ctx.strokeStyle = "#000"; ctx.stroke();
  const s = Math.floor(CYC[i] * R.cycleMs / 1000);
  document.getElementById("score").textContent = `${SCORE[2 * i]} - ${SCORE[2 * i + 1]}`;
  document.getElementById("clock").textContent =
    `${String(Math.floor(s / 60)).padStart(2, "0")}:${String(s % 60).padStart(2, "0")}`;
  const mt = MTEAM[i];
  document.getElementById("mode").textContent = R.modes[MODE[i]] + (mt === 0 || mt === 1 ? ` (${R.teams[mt]})` : "");
  document.getElementById("frame").textContent = `cycle ${CYC[i]} / ${CYC[N - 1]}`;
  seek.value = String(i);
}

function setFrame(i) { frame = Math.max(0, Math.min(N - 1, i | 0)); draw(); }
function setPlaying(p) { playing = p && N > 1; playBtn.textContent = playing ? "pause" : "play"; last = null; acc = 0; }
function tick() {   // a timer, not requestAnimationFrame: it also runs where nothing is painted (headless)
  const now = performance.now();
  if (playing) {
    if (last !== null) {
      acc += (now - last) * Number(speedSel.value) / R.cycleMs;
      const step = Math.floor(acc);
      if (step > 0) { acc -= step; if (frame + step >= N - 1) { setFrame(N - 1); setPlaying(false); }
                      else setFrame(frame + step); }
    }
    last = now;
  }
  setTimeout(tick, 16);
}
playBtn.onclick = () => { if (!playing && frame >= N - 1) setFrame(0); setPlaying(!playing); };
document.getElementById("back").onclick = () => { setPlaying(false); setFrame(frame - 1); };
document.getElementById("fwd").onclick = () => { setPlaying(false); setFrame(frame + 1); };
seek.oninput = () => setFrame(Number(seek.value));
window.addEventListener("keydown", e => {
  if (e.key === " ") { e.preventDefault(); playBtn.onclick(); }
  else if (e.key === "ArrowLeft") { setPlaying(false); setFrame(frame - 1); }
  else if (e.key === "ArrowRight") { setPlaying(false); setFrame(frame + 1); }
});
window.addEventListener("resize", layout);
const h = new URLSearchParams(location.hash.slice(1));
if (h.has("frame")) frame = Math.max(0, Math.min(N - 1, Number(h.get("frame")) | 0));
if (h.has("speed") && [...speedSel.options].some(o => o.value === h.get("speed"))) speedSel.value = h.get("speed");
setPlaying(!h.has("pause"));
layout();
tick();
</script>
</body></html>
"""
