// Boots the display page: loads the show, reads the URL parameters, builds the player, the
// controls, the calibration dialog and the status overlays, connects the server's remote control
// and exposes `window.ozomapf` (docs/display.md).
//
// URL parameters: t=SECONDS (start there), mode=robot|sharp|full, frozen=1 (never runs: a still
// picture for render and tests; hides the overlays), ui=0 (hide the overlays), rotate=1,
// px_per_mm=P (overrides the calibration), speed=S, show=URL, token=T, screen=K (one screen of an
// arena, docs/arena.md; with clock_fault=OFFSET_MS,DRIFT_PPM,DELAY_MS,JITTER_MS for the sync test).

import { loadCalibration } from "./calibration.js";
import { createCalibrationUi } from "./calibration-ui.js";
import { createControls } from "./controls.js";
import { fullPlanLanes } from "./draw-agents.js";
import { checkShow, fetchShow, inlineShow } from "./load-show.js";
import { createPlayer } from "./player.js";
import { createRecorder } from "./record.js";
import { attachReplay } from "./replay.js";
import { createStatus } from "./status.js";
import { createWakeLock } from "./wakelock.js";

const bootMs = performance.now(); // when this page's scripts began (the arena's rejoin time counts from here)
const params = new URLSearchParams(location.search);
const frozen = params.get("frozen") === "1";
// One screen of an arena: its module loads while the show does.
const arenaModule = params.has("screen") && !frozen && !inlineShow() ? import("./layout.js") : null;

// Until the show is there: the "loading" note (in the HTML, so it shows before any script runs)
// and the 10 cm bar at the calibrated length (status.js keeps it up to date afterwards).
function beforeTheShow() {
  if (frozen || params.get("ui") === "0") document.body.classList.add("bare");
  document.getElementById("check-bar").style.width = `${100 * loadCalibration(params).pxPerMm}px`;
}

function loaded() {
  document.getElementById("loading").hidden = true;
}

function showError(err) {
  loaded();
  const el = document.getElementById("load-error");
  el.textContent = `ozomapf: ${err.message ?? err}`;
  el.hidden = false;
  console.error(err);
}

async function loadAnyShow() {
  const inline = inlineShow();
  if (inline) return { show: checkShow(inline), served: false };
  return { show: await fetchShow(params), served: true };
}

// One screen of several (docs/arena.md): only from the server, never in the export.
async function loadArena(loaded) {
  if (!loaded.served || !arenaModule) return { ...loaded, arena: null };
  const m = await arenaModule;
  return { ...loaded, arena: await m.joinArena({ params, show: loaded.show, bootMs }) };
}

function boot({ show, served, arena }) {
  loaded();
  const wakeLock = createWakeLock();
  let controls = null;
  let status = null;
  let player = null;
  let readiness = null; // the run's checklist (readiness-panel.js), on a served page

  const onUpdate = (state) => {
    controls?.update(state);
  };
  player = createPlayer({
    show,
    mapCanvas: document.getElementById("map-layer"),
    agentCanvas: document.getElementById("agent-layer"),
    calibration: loadCalibration(params),
    mode: params.get("mode") ?? "robot",
    rotated: params.get("rotate") === "1",
    onUpdate,
    arena,
  });

  const refreshStatus = () => status.update(player);
  status = createStatus({
    show,
    onRotate: () => {
      player.setRotated(!player.rotated);
      refreshStatus();
    },
  });
  const calibrationUi = createCalibrationUi({
    dialog: document.getElementById("calibration"),
    getCalibration: () => player.calibration,
    onChange: (c) => {
      player.setCalibration(c);
      refreshStatus();
    },
  });

  // The actions, for the controls, the remote control and tests.
  // A run begins; the readiness gate is before it (actions.start, or the server's for the remote).
  const beginRun = () => {
    if (frozen) return;
    wakeLock.enable();
    player.start();
  };
  const actions = {
    start: () => {
      if (frozen) return;
      if (readiness && !readiness.allowsStart()) return readiness.refuse();
      beginRun();
    },
    pause: () => player.pause(),
    reset: () => {
      player.reset();
      wakeLock.disable();
    },
    toggle: () => (player.state().running ? actions.pause() : actions.start()),
    seek: (t) => player.seek(Number(t)),
    seekBy: (dt) => player.seekBy(dt),
    stepSeconds: () => player.stepSeconds(),
    setSpeed: (s) => player.setSpeed(s),
    changeSpeed: (d) => player.changeSpeed(d),
    setMode: (m) => player.setMode(m),
    nextMode: () => player.nextMode(),
    toggleRotation: () => {
      player.setRotated(!player.rotated);
      refreshStatus();
    },
    setRotated: (r) => {
      player.setRotated(r);
      refreshStatus();
    },
    openCalibration: () => calibrationUi.open(),
  };
  if (arena) {
    // One timeline for every screen: the server moves it and tells every page.
    actions.start = () => {
      wakeLock.enable();
      arena.command("start");
    };
    actions.pause = () => arena.command("pause");
    actions.reset = () => {
      arena.command("reset");
      wakeLock.disable();
    };
    actions.toggle = () => (player.state().running ? actions.pause() : actions.start());
    actions.seek = (t) => arena.command("seek", Number(t));
    actions.seekBy = (dt) => arena.command("seek", player.state().t_s + Number(dt));
  }
  if (!frozen) controls = createControls(actions);

  window.addEventListener("resize", () => {
    player.resize();
    refreshStatus();
  });

  if (arena) arena.attach(player); // the timeline is the server's
  else {
    if (params.has("speed")) player.setSpeed(Number(params.get("speed")));
    if (params.has("t")) player.seek(Number(params.get("t")));
    else player.reset();
  }
  refreshStatus();

  const api = {
    version: 1,
    ...actions,
    state: () => ({ ...player.state(), wake_lock: wakeLock.how, frozen, served, ...(arena ? { screen: arena.screen } : {}) }),
    frame: () => player.frame(),
    toScreen: (pt) => player.toScreen(pt),
    drawTimes: () => player.drawTimes(),
    // Each agent's color, lane offset and line width in the full-plan mode.
    fullPlanLanes: () => fullPlanLanes(show),
    renderAt: (t) => player.renderAt(Number(t)),
    calibration: () => ({ ...player.calibration }),
    setCalibration: (pxPerMm, method = "api") => {
      player.setCalibration({ pxPerMm: Number(pxPerMm), method, source: "api" });
      refreshStatus();
    },
    calibrationUi,
    show: () => show,
    // Called by the server's remote client on a `show` event: load the new show.
    showChanged: () => {
      if (served) location.reload();
    },
  };
  window.ozomapf = api;
  if (show.replay) attachReplay(show, api);
  else if (served && !frozen) createRecorder({ show, api });

  if (arena) api.arena = arena;
  if (served && !frozen) {
    // On an arena the server applies remote commands to the one timeline itself. A remote start
    // has passed the server's readiness gate (POST /api/remote refuses it otherwise), which is the
    // list's one source of truth: this page's copy of the list may not have heard the last tick yet.
    const hooks = arena ? { ...api, start: undefined, pause: undefined, reset: undefined } : { ...api, start: beginRun };
    import("../common/remote-client.js")
      .then((m) => {
        const remote = m.connectRemote(hooks);
        arena?.listen(remote.source);
      })
      .catch((err) => console.warn("ozomapf: no remote control", err));
    if (!show.replay) {
      import("./readiness-panel.js")
        .then((m) => {
          readiness = m.createReadiness({ show, api });
          api.readiness = readiness;
        })
        .catch((err) => console.warn("ozomapf: no readiness checklist", err));
    }
  }
  document.body.dataset.ready = "1";
}

beforeTheShow();
loadAnyShow().then(loadArena).then(boot).catch(showError);
