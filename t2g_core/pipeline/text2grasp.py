"""``Text2Grasp``: a point cloud and a prompt naming a part -> ranked, optimised hand grasps.

Stages (each timed, seconds, in ``GraspSet.timings``):
``validate`` (cloud checks, NaN rows dropped), ``parse`` (category and part
from the prompt), ``segment`` (TextSegNet: a part mask per part of the
category, or named part vs. rest when the category is unknown), ``field``
(distance fields of the cloud for the optimiser), ``diffusion``
(TextGraspDiff or the VAE proposes coarse grasps in the input frame),
``optimise`` (text-guided contact optimisation), ``hold`` (the opt-in hold
check), ``score`` (full hand mesh, scores), ``top_up`` (the whole second round
of candidates, when one is made), ``gripper`` (ranking, a parallel-jaw grasp
per hand grasp); ``wait`` (diffusion done, segment and field not yet) and
``total`` (wall time of the call). ``segment`` and ``field`` run on a second
thread while the diffusion samples (``parallel_stages``), so the stages add up
to more than the total. Everything stays in the input frame, metres.

Fallback for a category the models never saw: the prompt must still name a
part the models know; the segmenter must find that part on the cloud
(``min_part_points``), else ``InputError``.
"""
from __future__ import annotations

import contextlib
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, fields, replace

import numpy as np
import torch
from numpy.typing import ArrayLike

from t2g_core.domain.seeds import check_seed
from t2g_core.domain.taxonomy import CATEGORY_BY_KEY, PART_DISPLAY, template_prompt
from t2g_core.errors import InputError
from t2g_core.geometry.sampling import subsample_points
from t2g_core.geometry.validate import check_points
from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperConfig, gripper_grasps
from t2g_core.hand import load_hand
from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
from t2g_core.metrics.simulation import gravity_vector
from t2g_core.models.checkpoint import load_checkpoint
from t2g_core.models.diffusion.sampler import check_guidance, sampling_schedule
from t2g_core.models.grasp_codec import unpack
from t2g_core.models.inference import generate_grasps, segment_part, segment_parts
from t2g_core.models.text_encoder import load_text_encoder
from t2g_core.optim import OptimConfig, build_object_field, optimise_grasps
from t2g_core.pipeline.checkpoints import checkpoint_path
from t2g_core.pipeline.device import check_device
from t2g_core.pipeline.hold_check import hold_displacement_cm
from t2g_core.pipeline.presets import FAST, SettingsPreset, get_preset
from t2g_core.pipeline.scoring import palmar_mask, score_grasps
from t2g_core.text.part_meaning import PartMeaning
from t2g_core.text.prompt_parse import parse_prompt


MAX_POINT_RADIUS_M = 0.02
MAX_DORSAL_WEIGHT = 1000.0  # the term's weight past which fingers are pushed off the object (NOTES.md)
MAX_CANDIDATES_PER_GRASP = 8


def check_dorsal_weight(value) -> float:
    """``value`` as the optimiser's dorsal weight (``OptimConfig.w_dorsal``), or InputError saying why not."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not 0.0 <= float(value) <= MAX_DORSAL_WEIGHT:  # also refuses NaN
        raise InputError(f"dorsal_weight must be a number from 0 to {MAX_DORSAL_WEIGHT:g}, got {value!r}")
    return float(value)


def check_candidates_per_grasp(value) -> int:
    """``value`` as a number of candidates per grasp returned, or InputError saying why not."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) \
            or not 1 <= int(value) <= MAX_CANDIDATES_PER_GRASP:
        raise InputError(f"candidates_per_grasp must be an integer from 1 to {MAX_CANDIDATES_PER_GRASP}, "
                         f"got {value!r}")
    return int(value)


def preset_optim(preset: SettingsPreset, base: OptimConfig = OptimConfig()) -> OptimConfig:
    """``base`` with the optimiser settings of ``preset``: its budget, stopping rule, closure and
    others weights, and ``OptimConfig``'s default learning rates times its ``opt_lr_scale``."""
    paper = OptimConfig()
    return replace(base, iterations=preset.opt_iterations, tolerance=preset.opt_tolerance, window=preset.opt_window,
                   w_closure=preset.opt_closure, w_others=preset.opt_others,
                   lr_pose=paper.lr_pose * preset.opt_lr_scale,
                   lr_betas=paper.lr_betas * preset.opt_lr_scale, lr_transl=paper.lr_transl * preset.opt_lr_scale)


@dataclass(frozen=True)
class PipelineConfig:
    """Run-time options; ``synthesize`` keyword arguments override them per call. The sampler and
    optimiser settings default to the ``fast`` preset; ``for_preset`` gives another preset's."""

    diffusion_steps: int | None = FAST.diffusion_steps  # None: the model's T (100)
    eta: float = FAST.eta  # 0: deterministic DDIM, 1: DDPM (models.diffusion.sampler)
    guidance: float | None = None  # classifier-free guidance scale; None: the diffusion model's cfg.guidance
    optim: OptimConfig = preset_optim(FAST)
    field_points: int = 2048  # cloud points used for the fields, segment masks and scores
    # m: the object field counts a sphere this big round each cloud point as the object, so the
    # optimiser keeps the hand that far clear of the points. Larger: less penetration of the true
    # surface, weaker holds (docs/INTERFACES.md has the measured trade-off).
    field_point_radius: float = 0.0025
    min_part_points: int = 20  # fewer points on the named part: "part not found" (unknown category)
    part_fallback_share: float = 0.1  # known category, part rated low everywhere: its top 10 % of points
    opt_vertices: int = 600  # hand vertices skinned during optimisation
    max_input_points: int = 1_000_000
    # torch intra-op threads while a request runs (None: leave torch's setting). The stages run
    # many small ops that gain nothing from more threads, and on a machine whose cores other
    # processes also use, every multi-threaded op waits for a descheduled thread.
    num_threads: int | None = 1
    # Segment and field on a second thread while the diffusion samples.
    # Two busy threads make the GIL reach a third one late: where other Python threads must stay
    # responsive, run the pipeline in its own process (pipeline.process; the ROS node does).
    parallel_stages: bool = True
    # The networks see the template prompt ("Grasp the handle of the mug") of the category and part
    # the parser read from the user's words, when the category is known; else the words themselves.
    # The parser knows synonyms and free phrasing; the networks follow best the phrasings they were
    # trained on.
    canonical_prompts: bool = True
    # Grasps made per grasp returned when the optimisation runs: all are optimised and scored
    # (scoring.rank_key: contact on the named part first), the best ``num_grasps`` returned.
    candidates_per_grasp: int = FAST.candidates_per_grasp
    # A parallel-jaw gripper grasp per hand grasp (GraspSet.gripper; t2g_core.gripper); None: none.
    gripper: GripperConfig | None = GripperConfig()
    # Simulate every candidate against the cloud (pipeline.hold_check) and rank the ones that hold
    # the object first (scores' hold_cm); gravity along ``gravity`` in the cloud's frame. About 20 ms
    # per candidate on one core, so off by default.
    hold_check: bool = False
    gravity: tuple[float, float, float] = (0.0, 0.0, -1.0)
    # When fewer candidates than grasps asked for touch the named part most (by the segmenter's
    # labels), one more round of as many candidates is made and ranked with the first: small
    # parts (a bottle's neck) get twice the candidates, parts the first round finds cost nothing.
    top_up: bool = True

    def __post_init__(self) -> None:
        gravity_vector(self.gravity)
        if not 0.0 <= self.field_point_radius <= MAX_POINT_RADIUS_M:
            raise InputError(f"field_point_radius must lie in [0, {MAX_POINT_RADIUS_M}] m, "
                             f"got {self.field_point_radius!r}")

    def for_preset(self, preset: str | SettingsPreset) -> "PipelineConfig":
        """This config with the sampler and optimiser settings of ``preset`` ("fast", "paper"); the
        learning rates become ``OptimConfig``'s defaults times the preset's ``opt_lr_scale``."""
        p = get_preset(preset)
        return replace(self, diffusion_steps=p.diffusion_steps, eta=p.eta, candidates_per_grasp=p.candidates_per_grasp,
                       optim=preset_optim(p, self.optim))


class Text2Grasp:
    """The loaded models and hand; reusable and thread-safe (calls run one at a time)."""

    def __init__(self, hand, generator, segnet, text_encoder, config: PipelineConfig = PipelineConfig(),
                 *, device: str = "cpu", meta: dict | None = None) -> None:
        self.hand = hand
        self.generator = generator
        self.segnet = segnet
        self.text_encoder = text_encoder
        self.config = config
        self.device = device
        self.meta = meta or {}
        self.vocabulary: dict[str, tuple[str, ...]] = {
            k: tuple(v) for k, v in (self.meta.get("vocabulary") or {}).items()}
        self._skin = VertexSubset(hand, spread_vertex_ids(hand, config.opt_vertices)).to(device)
        # (V,) bool, the hand's palmar-side vertices (scoring.palmar_mask): the scores' palmar share
        self.palmar = palmar_mask(hand)
        # the optimised skin's vertices off the palmar side, for the optimiser's dorsal term
        self._dorsal = torch.as_tensor(~self.palmar[self._skin.ids.cpu().numpy()], device=device)
        # the hold check's hand: a hull per bone, its corners named on the rest pose
        self._bones = hand.layer.lbs_weights.argmax(1).cpu().numpy()
        self._rest = hand.layer.v_template.detach().cpu().numpy()
        self._meaning = PartMeaning(self._sentence_embeddings)
        self._lock = threading.Lock()
        # torch's thread count is per thread (OpenMP): the side thread sets its own once, or its
        # stages would run on all cores, and on a loaded machine round differently from run to run.
        threads = {} if config.num_threads is None else {"initializer": torch.set_num_threads,
                                                         "initargs": (config.num_threads,)}
        self._side = ThreadPoolExecutor(max_workers=1, thread_name_prefix="t2g-part-field", **threads) \
            if config.parallel_stages else None

    @classmethod
    def from_pretrained(cls, checkpoint_dir: str | None = None, *, hand: str = "openhand",
                        mano_path: str | None = None, device: str = "cpu", generator: str = "diffusion",
                        config: PipelineConfig = PipelineConfig(), preset: str | None = None) -> "Text2Grasp":
        """Load the shipped (or ``checkpoint_dir``'s) models and a hand model on ``device`` ("cpu",
        "cuda", "cuda:N").

        ``generator``: "diffusion" (TextGraspDiff), "diffusion_add" (the add-fusion
        ablation) or "vae" (the baseline). ``preset`` ("fast", "paper"; ``pipeline.presets``)
        replaces ``config``'s sampler and optimiser settings.
        """
        device = check_device(device)
        if preset is not None:
            config = config.for_preset(preset)
        # the hand first: a wrong MANO path is reported before the slow text encoder loads
        hand_model = load_hand(hand, mano_path=mano_path, device=device)
        gen, meta = load_checkpoint(checkpoint_path(generator, checkpoint_dir), device)
        seg, _ = load_checkpoint(checkpoint_path("segnet", checkpoint_dir), device)
        gen.eval()
        seg.eval()
        text = load_text_encoder(gen.cfg.condition.text_encoder, device=device)
        return cls(hand_model, gen, seg, text, config, device=device, meta=meta)

    # ------------------------------------------------------------------ public
    def synthesize(self, points: ArrayLike, prompt: str, num_grasps: int = 20, seed: int | None = None, *,
                   category: str | None = None, opt_mode: str | None = None,
                   opt_iterations: int | None = None, diffusion_steps: int | None = None,
                   canonical_prompt: bool | None = None, candidates_per_grasp: int | None = None,
                   preset: str | None = None, eta: float | None = None,
                   guidance: float | None = None, gripper: GripperConfig | None = None,
                   hold_check: bool | None = None, gravity: ArrayLike | None = None,
                   top_up: bool | None = None, dorsal_weight: float | None = None) -> GraspSet:
        """Grasps for ``prompt`` on ``points`` (N, 3) m, any frame; ranked best first (see scoring.rank_key).

        ``category`` is a hint when the prompt does not name the object. ``preset`` ("fast",
        "paper") takes that preset's sampler and optimiser settings for this call instead of the
        config's; ``diffusion_steps``, ``eta``, ``guidance``, ``opt_iterations``,
        ``candidates_per_grasp`` and ``canonical_prompt`` then override single ``PipelineConfig``
        fields of those names; ``gripper`` is the gripper of this call's gripper grasps (None: the
        config's, which may be none). ``hold_check`` simulates each candidate held against gravity
        (along ``gravity``, in the frame of ``points``) and ranks those that hold first. ``top_up``
        (None: the config's) makes a second round of candidates when fewer of the first touch the
        named part most than ``num_grasps`` (``PipelineConfig.top_up``). ``dorsal_weight`` (None:
        the config's ``optim.w_dorsal``, 0 in the presets) weighs the optimiser's term keeping the
        back of the hand and the knuckles off the object: more grasps touch with the palm and the
        finger pads and penetrate less, and a few more let the object slip (docs/INTERFACES.md).
        Raises ``InputError`` for bad input (message says what to change).
        """
        if not isinstance(num_grasps, (int, np.integer)) or not 1 <= int(num_grasps) <= 1024:
            raise InputError(f"num_grasps must be an integer from 1 to 1024, got {num_grasps!r}")
        seed = check_seed(seed)
        config = self.config if preset is None else self.config.for_preset(preset)
        candidates = check_candidates_per_grasp(config.candidates_per_grasp if candidates_per_grasp is None
                                                else candidates_per_grasp)
        optim = config.optim
        if opt_mode is not None or opt_iterations is not None:
            if opt_iterations is not None and (isinstance(opt_iterations, bool) or not isinstance(
                    opt_iterations, (int, np.integer)) or not 0 <= int(opt_iterations) <= 10_000):
                raise InputError(f"opt_iterations must be an integer from 0 to 10000, got {opt_iterations!r}")
            optim = replace(optim, mode=opt_mode or optim.mode,
                            iterations=optim.iterations if opt_iterations is None else int(opt_iterations))
        if dorsal_weight is not None:
            optim = replace(optim, w_dorsal=check_dorsal_weight(dorsal_weight))
        sampling = (config.diffusion_steps if diffusion_steps is None else diffusion_steps,
                    config.eta if eta is None else eta, config.guidance if guidance is None else guidance)
        if self.generator.kind == "diffusion":
            sampling_schedule(self.generator.cfg.schedule, *sampling[:2])  # checks them before any work
            if sampling[2] is not None:
                check_guidance(sampling[2])
        if gripper is not None and not isinstance(gripper, GripperConfig):
            raise InputError(f"gripper must be a t2g_core.gripper.GripperConfig, got {type(gripper).__name__}")
        hold = config.hold_check if hold_check is None else hold_check
        if not isinstance(hold, (bool, np.bool_)):
            raise InputError(f"hold_check must be true or false, got {hold!r}")
        down = tuple(gravity_vector(config.gravity if gravity is None else gravity))
        second = config.top_up if top_up is None else top_up
        if not isinstance(second, (bool, np.bool_)):
            raise InputError(f"top_up must be true or false, got {second!r}")
        with self._lock, _intra_op_threads(self.config.num_threads):
            return self._run(points, prompt, int(num_grasps), seed, category, optim, sampling, canonical_prompt,
                             int(candidates), self.config.gripper if gripper is None else gripper,
                             down if hold else None, bool(second))

    def segment(self, points: ArrayLike, prompt: str, *, category: str | None = None, seed: int | None = None,
                canonical_prompt: bool | None = None) -> PartMask:
        """TextSegNet on its own: the probability that each input point lies on the named part
        (``canonical_prompt`` as in ``synthesize``)."""
        pts = check_points(points, max_points=self.config.max_input_points)
        seed = check_seed(seed)
        with self._lock, _intra_op_threads(self.config.num_threads):
            category, part, _ = self._parse(prompt, category)
            words = self._network_prompt(prompt, category, part, canonical_prompt)
            prob = segment_part(self.segnet, self.text_encoder, pts, words, seed=seed)
        return PartMask(points=pts, probability=prob, prompt=prompt, part=part, category=category)

    # ------------------------------------------------------------------ stages
    def _run(self, points, prompt, num, seed, category, optim: OptimConfig,
             sampling: tuple[int | None, float, float | None],
             canonical: bool | None, candidates: int, gripper_config: GripperConfig | None,
             gravity: tuple[float, float, float] | None, top_up: bool) -> GraspSet:
        start = time.perf_counter()
        timings: dict[str, float] = {}
        clock = _Clock(timings)
        pts = check_points(points, max_points=self.config.max_input_points)
        clock.lap("validate")

        category, part, parts = self._parse(prompt, category)
        words = self._network_prompt(prompt, category, part, canonical)
        clock.lap("parse")

        optimising = optim.mode != "none" and optim.iterations > 0
        made = num * candidates if optimising else num
        sub = pts[subsample_points(pts, min(self.config.field_points, len(pts)), seed=seed)]
        # The segmenter and the object field do not depend on the sampled grasps: they run on a
        # second thread while the diffusion samples (torch and cKDTree release the GIL), unless
        # parallel_stages is off.
        side_timings: dict[str, float] = {}
        side = self._side.submit(self._part_field, sub, pts, words, category, part, parts, seed, side_timings) \
            if self._side is not None else _done(self._part_field(sub, pts, words, category, part, parts, seed,
                                                                   side_timings))
        clock.restart()  # submitting is not a stage
        try:
            g = self._propose(pts, words, made, seed, sampling)
            clock.lap("diffusion")
        finally:
            labels, part_names, field, part_prob = side.result()  # also re-raises its errors
        clock.lap("wait")
        timings.update(side_timings)

        judged = self._judge(g, field, optim, sub, labels, part_names, part, part_prob, gravity, clock)
        if optimising and top_up and int((judged.scores["contact_part"] == part).sum()) < num:
            began = time.perf_counter()
            g = self._propose(pts, words, made, None if seed is None else (seed + 1) % 2**31, sampling)
            judged = judged.join(self._judge(g, field, optim, sub, labels, part_names, part, part_prob, gravity,
                                             _Clock({})))
            timings["top_up"] = time.perf_counter() - began
            clock.restart()
        order = np.argsort(-judged.scores["score"], kind="stable")[:num]  # the best num of the candidates
        o = torch.as_tensor(order, device=self.device)
        vertices, joints = judged.vertices[o].cpu().numpy(), judged.joints[o].cpu().numpy()
        gripper = None if gripper_config is None else gripper_grasps(
            vertices, joints, sub, labels, part_names, part, field, gripper_config, part_probability=part_prob)
        clock.lap("gripper")
        timings["total"] = time.perf_counter() - start  # wall time: segment and field overlap diffusion
        return GraspSet(
            pose=judged.pose[o].cpu().numpy(), betas=judged.betas[o].cpu().numpy(),
            transl=judged.transl[o].cpu().numpy(), fingers=judged.fingers[order], vertices=vertices,
            faces=self.hand.faces_np, joints=joints, scores={k: v[order] for k, v in judged.scores.items()},
            prompt=prompt, part=part, category=category, hand=self.hand.name, timings=timings,
            points=sub, point_labels=labels, point_part_names=part_names, gripper=gripper,
        )

    def _propose(self, pts: np.ndarray, words: str, count: int, seed: int | None,
                 sampling: tuple[int | None, float, float | None]) -> dict[str, torch.Tensor]:
        """``count`` coarse grasps of the generator (TextGraspDiff or the VAE) for ``words`` on ``pts``,
        unpacked into tensors on the device (input frame, m)."""
        vec = generate_grasps(self.generator, self.text_encoder, pts, words, count, seed=seed, steps=sampling[0],
                              eta=sampling[1], guidance=sampling[2], hand=self.hand)
        return {k: torch.as_tensor(v, dtype=torch.float32, device=self.device) for k, v in unpack(vec).items()}

    def _judge(self, g: dict[str, torch.Tensor], field, optim: OptimConfig, sub, labels, part_names, part,
               part_prob, gravity, clock: "_Clock") -> "_Candidates":
        """Optimise, skin, hold-check (with ``gravity``) and score the candidates ``g``."""
        res = optimise_grasps(self._skin, g["pose"], g["betas"], g["transl"], g["fingers"], field, optim,
                              dorsal=self._dorsal)
        clock.lap("optimise")
        with torch.no_grad():
            out = self.hand(res.pose, res.betas, res.transl)
        fingers = g["fingers"].cpu().numpy().astype(np.int8)
        hold_cm = None
        if gravity is not None:
            hold_cm = hold_displacement_cm(out.vertices.cpu().numpy(), self._bones, sub, gravity,
                                           reference=self._rest)
            clock.lap("hold")
        scores = score_grasps(out.vertices, self.hand.tip_vertex_ids, fingers, sub, labels, part_names, part, field,
                              part_probability=part_prob, hold_cm=hold_cm, palmar_mask=self.palmar)
        clock.lap("score")
        return _Candidates(res.pose, res.betas, res.transl, fingers, out.vertices, out.joints, scores)

    def _part_field(self, sub, pts, prompt, category, part, parts, seed, timings: dict[str, float]):
        """Labels, part names and the named part's probability of ``sub`` (``_segment``; in the frame
        of the whole cloud ``pts``) and the object field of the named part."""
        with _intra_op_threads(self.config.num_threads):  # the setting is per thread
            clock = _Clock(timings)
            labels, part_names, prob = self._segment(sub, pts, prompt, category, part, parts, seed)
            clock.lap("segment")
            field = build_object_field(sub, labels == part_names.index(part), device=self.device,
                                       point_radius=self.config.field_point_radius)
            clock.lap("field")
        return labels, part_names, field, prob

    def _network_prompt(self, prompt: str, category: str | None, part: str, canonical: bool | None) -> str:
        """What the networks read: the template prompt of (category, part) when ``canonical`` (None:
        ``PipelineConfig.canonical_prompts``) and the category is known, else the user's words."""
        use = self.config.canonical_prompts if canonical is None else bool(canonical)
        return template_prompt(category, part) if use and category is not None else prompt

    def _sentence_embeddings(self, sentences: list[str]) -> np.ndarray:
        """(n, D) unit-length sentence embeddings of the frozen text encoder (one batched call: the
        part descriptions come in a fixed batch, so every process encodes them alike)."""
        pooled = self.text_encoder.encode(sentences).pooled
        return torch.nn.functional.normalize(pooled, dim=-1).numpy()

    def read_prompt(self, prompt: str, *, category: str | None = None) -> tuple[str | None, str]:
        """(category key or None, part key) that ``prompt`` asks for, as ``synthesize`` reads it.

        The words first (``text.prompt_parse``; ``category`` is the hint when the prompt names no
        object); when none names a part of a known object, the part is read by meaning
        (``text.part_meaning``: "hold the mug where the coffee is" is the mug's body); an unknown
        object's part is never guessed. Raises InputError, saying what to name, when no part is read.
        """
        cat, part, _ = self._parse(prompt, category)
        return cat, part

    def _parse(self, prompt, category_hint) -> tuple[str | None, str, tuple[str, ...]]:
        """``read_prompt``, and the category's parts (the named part alone for an unknown object)."""
        if not isinstance(prompt, str):
            raise InputError(f"prompt must be a string, got {type(prompt).__name__}")
        if category_hint is not None and category_hint not in CATEGORY_BY_KEY:
            raise InputError(f"unknown category {category_hint!r}; known: {', '.join(CATEGORY_BY_KEY)}")
        parsed = parse_prompt(prompt, category_hint=category_hint)
        if parsed.part is None and parsed.category is not None:
            cat = CATEGORY_BY_KEY[parsed.category]
            meant = self._meaning.match(parsed.text, cat.key)
            if meant is not None:
                return cat.key, meant.part, cat.parts
            raise InputError(f"the prompt {prompt[:80]!r} names no part of a {cat.display}; its parts are: "
                             f"{', '.join(PART_DISPLAY[p] for p in cat.parts)}")
        if parsed.part is None and parsed.landmark_parts:
            named = ", ".join(PART_DISPLAY.get(p, p) for p in parsed.landmark_parts)
            raise InputError(f"the prompt {prompt[:80]!r} names the {named} only as a landmark; name the object "
                             f"(e.g. 'the bottle'), whose parts tell what lies beside it, or the part to hold")
        if parsed.part is None:
            raise InputError(f"the prompt {prompt[:80]!r} names no graspable part I know; name one, e.g. "
                             f"'grasp the handle of the mug' (parts: {', '.join(sorted(PART_DISPLAY))})")
        cat = parsed.category
        if cat is not None:
            parts = CATEGORY_BY_KEY[cat].parts
            if parsed.part not in parts:
                raise InputError(f"a {CATEGORY_BY_KEY[cat].display} has no {PART_DISPLAY[parsed.part]}; "
                                 f"its parts are: {', '.join(PART_DISPLAY[p] for p in parts)}")
            return cat, parsed.part, parts
        return None, parsed.part, (parsed.part,)

    def _segment(self, sub, pts, prompt, category, part, parts, seed) -> tuple[np.ndarray, tuple[str, ...], np.ndarray]:
        """Labels (n,) of the subsampled cloud (index into part_names), the part names and the
        probability (n,) that each point lies on the named part, from TextSegNet (which sees
        ``sub`` in the canonical frame of the whole cloud ``pts``).

        Known category: each point takes the part whose prompt the segmenter rates
        highest. When that leaves the named part fewer than ``min_part_points``
        points (a known object whose part the segmenter rates low everywhere),
        the named part falls back to its ``part_fallback_share`` most probable
        points. Unknown category: the named part against the rest; finding too
        few points there is an InputError (the object may not have that part).
        """
        if category is None:
            prob = segment_part(self.segnet, self.text_encoder, sub, prompt, seed=seed, frame_points=pts)
            labels = (prob < 0.5).astype(np.int64)  # 0: the named part, 1: the rest
            names = (part, "rest")
            if int((labels == 0).sum()) < self.config.min_part_points:
                raise InputError(f"the segmenter finds no {PART_DISPLAY.get(part, part)} on this cloud "
                                 f"(fewer than {self.config.min_part_points} of {len(sub)} points); check the "
                                 f"object and the prompt")
            return labels, names, prob
        probs = segment_parts(self.segnet, self.text_encoder, sub,
                              [prompt if p == part else template_prompt(category, p) for p in parts], seed=seed,
                              frame_points=pts)
        labels = probs.argmax(0).astype(np.int64)
        target = parts.index(part)
        if int((labels == target).sum()) < self.config.min_part_points:
            keep = max(self.config.min_part_points, int(self.config.part_fallback_share * len(sub)))
            labels[np.argsort(-probs[target], kind="stable")[:keep]] = target
        return labels, parts, probs[target]


@dataclass
class PartMask:
    """Segmentation of a cloud: points (N, 3) m (NaN rows dropped), probability (N,) of the named part."""

    points: np.ndarray
    probability: np.ndarray
    prompt: str
    part: str
    category: str | None

    @property
    def mask(self) -> np.ndarray:
        return self.probability >= 0.5


@contextlib.contextmanager
def _intra_op_threads(num: int | None):
    """Run with ``num`` torch intra-op threads, restoring the previous count (process-wide setting)."""
    if num is None:
        yield
        return
    before = torch.get_num_threads()
    torch.set_num_threads(num)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def _done(value) -> Future:
    future: Future = Future()
    future.set_result(value)
    return future


@dataclass(frozen=True)
class _Candidates:
    """Judged candidates: hand parameters, fingers (G, 5), skins and joints (m) and scores (G,)."""

    pose: torch.Tensor
    betas: torch.Tensor
    transl: torch.Tensor
    fingers: np.ndarray
    vertices: torch.Tensor
    joints: torch.Tensor
    scores: dict[str, np.ndarray]

    def join(self, other: "_Candidates") -> "_Candidates":
        """These candidates followed by ``other``'s."""
        def cat(a, b):
            return torch.cat([a, b]) if isinstance(a, torch.Tensor) else np.concatenate([a, b])

        arrays = [cat(getattr(self, f.name), getattr(other, f.name)) for f in fields(self) if f.name != "scores"]
        return _Candidates(*arrays, {k: cat(v, other.scores[k]) for k, v in self.scores.items()})


class _Clock:
    def __init__(self, timings: dict[str, float]) -> None:
        self.timings = timings
        self.t = time.perf_counter()

    def restart(self) -> None:
        self.t = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.timings[name] = now - self.t
        self.t = now
