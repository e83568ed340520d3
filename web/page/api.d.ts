// `window.physcam`: physcam's page API, for tests, embedding and classroom scripts. Every member but
// `ready` throws `Error("physcam is not ready yet: …")` until `ready` has resolved. Positions are in
// world metres, orientations `[w, x, y, z]` (body → world), times in seconds, forces in N, torques in
// N·m, rectangles `[x, y, width, height]` in CSS pixels.

declare const physcam: Physcam;

interface Window {
  physcam: Physcam;
}

interface Physcam {
  /** Resolves after the first rendered frame with the scene; rejects when the page cannot start. */
  readonly ready: Promise<{ backend: 'webgpu' | 'webgl2' }>;

  // ---- the selected camera and its parameters
  /** The selected camera's state, and the input devices. */
  state(): PageState;
  /** The selected camera's parameter document. */
  params(): ParamsDocument;
  /** Applies a parameter document (object or JSON text) to the selected camera; throws with the validation message. */
  setParams(doc: ParamsDocument | string): void;
  /** Every preset with the reason for its values. */
  presets(): PagePreset[];
  /** Puts the selected camera back where the scene started it. */
  resetCamera(): void;
  /** Puts every camera back where the scene started it, at rest (a take on the timeline leaves it). */
  resetCameras(): Promise<PageCamera[]>;
  /** The share link of what is shown now. */
  shareUrl(): string;

  // ---- scenes
  /** Shows a glTF scene (a URL or the file's bytes); rejects with the message (the old scene stays). A second call cancels the first. */
  loadScene(src: string | ArrayBuffer, name?: string): Promise<LoadedScene>;
  /** Cancels the scene load in progress; its `loadScene` promise rejects with "…: loading was cancelled". */
  cancelSceneLoad(): void;

  // ---- figures and messages
  /** Frame times (the app's CPU time per frame: median and longest of the last 120, the last 60), the backend, the scene's size. */
  stats(): PageStats;
  /** The wasm heap (grows, never shrinks), the JS heap (Chromium), what the shown scene holds in the heap and on the GPU. */
  memory(): Memory;
  /** The recent messages shown over the view, oldest first. */
  messages(): PageMessage[];

  // ---- devices
  /** The same as the panel's *Connect 3D mouse* (needs a user gesture). */
  connect3dMouse(): Promise<void>;
  /** The phone's motion as a source: whether it can be had, its attitudes (degrees), the torque it applies. */
  motion(): PageMotion & MotionStatus;
  /** Turns the phone's motion on; rejects with the reason (no sensors, no HTTPS, permission denied). Must follow a tap where the browser asks (iOS). */
  enableMotion(): Promise<PageMotion & MotionStatus>;
  /** Turns the phone's motion off. */
  disableMotion(): Promise<PageMotion & MotionStatus>;
  /** The current attitude becomes neutral. */
  recentreMotion(): void;

  // ---- takes
  record: {
    /** Starts recording a take of the selected camera. */
    start(): void;
    /** Stops recording; resolves with the take once the app has finished it (it is also kept). */
    stop(): Promise<TakeDocument>;
  };
  /** The timeline: the take on it, where, how fast; what is being recorded or re-recorded. */
  playback(): PagePlayback;
  /** The current take's document, or null. */
  take(): TakeDocument | null;
  /** Plays a take (document or text; throws on a bad one); resolves at its end, or when it leaves the timeline. */
  replay(take: TakeDocument | string, options?: { speed?: number; loop?: boolean }): Promise<PagePlayback>;
  /** Goes to `t` s on the timeline. */
  seek(t: number): Promise<PagePlayback>;
  /** Takes the take off the timeline (as Esc). */
  stop(): Promise<void>;
  /** Re-records `channels` of `take` (null: the current one) under the live input; resolves with the new take when the pass ends. */
  rerecord(take: TakeDocument | string | null, options?: { channels?: Channel[] | string }): Promise<TakeDocument>;
  /** A take as a file: its JSON text, its path as CSV text, or as glTF (`.glb` bytes: an animated camera). */
  exportTake(take: TakeDocument | string, format?: 'json' | 'csv'): string;
  exportTake(take: TakeDocument | string, format: 'glb'): Uint8Array;
  /** The takes kept in this browser, newest first. */
  takes(): Promise<TakeEntry[]>;
  /** Adds a take to the kept list; resolves with its id. */
  keepTake(take: TakeDocument | string): Promise<string>;

  // ---- the classroom
  /** Every camera, in view order. */
  cameras(): PageCamera[];
  /** Where each view is, and where the selected camera's mount diagram is drawn. */
  panes(): PanePlace[];
  /** What the plot dock draws now: each camera's line as runs, split where a camera jumped. */
  plot(): PagePlot;

  // ---- rooms
  /** Opens a room as its lecturer (needs the room server: `cargo xtask serve` or physcam-server); resolves once connected. */
  openRoom(options?: { name?: string }): Promise<PageRoom>;
  /** Joins a lecturer's room as a student (follows it) or as a phone (its 3D mouse, once allowed); throws for a bad code or a refusal. */
  joinRoom(code: string, options?: { as?: 'student' | 'phone'; name?: string }): Promise<PageRoom>;
  /** Leaves the room. */
  leaveRoom(): Promise<void>;
  /** This page's room, or null. */
  room(): PageRoom | null;
  /** A student: follow the lecturer (true) or fly on its own from where its cameras are (false). */
  follow(on?: boolean): Promise<PageRoom | null>;
  /** The lecturer: let phone `id` (from `room().requests`) drive its cameras. */
  allowPhone(id: number): Promise<PageRoom | null>;
  /** The lecturer: its flying students' cameras (its overview draws them). */
  classCameras(): PageClassCamera[];
  /** Replaces the cameras with 1–4 views (preset names, parameter documents or `{name, preset | params}`), all under the live input from the selected camera's pose; throws for a bad list. */
  compare(views: (string | ParamsDocument | { name: string; preset?: string; params?: ParamsDocument })[]): Promise<PageCamera[]>;
  /** Opens a lesson document (or the built-in one) at a step; throws with its first problem, and nothing changes. */
  lesson(doc?: LessonDocument | string, options?: { step?: number; source?: string }): Promise<PageLesson | null>;
  /** Goes to step `i` (from 0) of the open lesson. */
  lessonStep(i: number): Promise<PageLesson | null>;
  /** The open lesson and its step, or null. */
  lessonState(): PageLesson | null;
  /** Closes the lesson: the cameras (names, parameters, poses), the selection and the overview from before it opened come back. */
  closeLesson(): Promise<PageCamera[]>;
  /** The built-in lesson's document. */
  builtinLesson(): LessonDocument;
  /** The scene's viewpoints, then the user's bookmarks for it. */
  viewpoints(): Viewpoint[];
  /** Puts every camera at a viewpoint, at rest. */
  goToViewpoint(name: string): Promise<void>;
  /** Shows the overview beside the views. */
  setOverview(kind: 'off' | 'top-down' | 'chase'): Promise<void>;
  /** Sets the UI scale (1–2.5); resolves with the scale in use. */
  setUiScale(x: number): Promise<number>;
  /** The UI scale in use. */
  uiScale(): number;
  /** Where the panel and its button are, and the canvas's drawing ratio and sizes. */
  layout(): PageLayout & BufferInfo;

  /** Test hook: makes the app panic on its next frame, to check the panic overlay. */
  __panicForTest(): void;
}

// ---- what the page itself makes (not Rust values) ----

/** A parameter document (`docs/parameters.md`): every key but `version` is optional. */
type ParamsDocument = { version: 1 } & { [key: string]: JsonValue };

/** A take document (`docs/formats.md`). */
type TakeDocument = {
  take: 1;
  name: string;
  params: ParamsDocument;
  layers: { channels: Channel[]; params: ParamsDocument; drives: number[][] }[];
  path: { every: number; samples: number[][] };
  [key: string]: JsonValue;
};

/** A lesson document (`docs/formats.md`). */
type LessonDocument = { lesson: 1; title: string; steps: { [key: string]: JsonValue }[] };

/** A channel a re-recording drives: world x, y, z of the position, a pan–tilt head's angles, or a group. */
type Channel = 'x' | 'y' | 'z' | 'yaw' | 'pitch' | 'roll' | 'position' | 'orientation';

/** A kept take, as the browser's list has it. */
type TakeEntry = { id: string; name: string; duration: number; layers: number; created: number };

/** What `loadScene` resolves with: the scene's size (bounds in the file's metres) and what was not read. */
type LoadedScene = { triangles: number; bounds: { min: [number, number, number]; max: [number, number, number] }; warnings: string[] };

/** Memory now, bytes (`jsHeapBytes`: null outside Chromium). */
type Memory = { wasmBytes: number; jsHeapBytes: number | null; sceneBytes: number; gpuBytes: number };

/** Whether the phone's motion can be had here. */
type MotionStatus = { available: boolean; secure: boolean; permission: 'granted' | 'denied' | 'prompt' | 'unneeded' };

/** The canvas: the drawing ratio (`min(devicePixelRatio, 2)`), the screen's, its CSS size and its buffer's pixels. */
type BufferInfo = { ratio: number; screenRatio: number; css: [number, number]; buffer: [number, number] };
