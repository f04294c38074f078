"""Every prompt a training view can draw, so the frozen text encoder runs once per prompt up front.

``GraspDataset`` and ``PartSegDataset`` draw their prompts with
``t2g_core.data.dataset.sample_text``: a template per (category, part), or one
of a fixed pool of train phrasings (``prompt_pool`` of them), each possibly
replaced by one of its fixed rewrites (``text_augment``). This module
lists that set; with an unbounded pool (``prompt_pool=0``) there is no such
set and the encoder's per-prompt cache does the work.
"""
from __future__ import annotations

from t2g_core.data.dataset import SplitData, ViewOptions, _phrasings
from t2g_core.domain import taxonomy
from t2g_core.text.augment import rewrites


def training_prompts(splits: list[SplitData], opts: ViewOptions) -> list[str] | None:
    """The prompts views of ``splits`` can draw under ``opts``, in a fixed order; None when
    personalised prompts come from an unbounded pool."""
    personalised = opts.text_style != "template"
    if personalised and opts.prompt_pool == 0:
        return None
    out: dict[str, None] = {}
    for split in splits:
        for category, parts in split.vocabulary().items():
            for part in parts:
                drawn: list[str] = []
                if opts.text_style != "personalised":
                    drawn.append(taxonomy.template_prompt(category, part))
                if personalised:
                    drawn += _phrasings(category, part, opts.prompt_pool)
                out.update(dict.fromkeys(drawn))
                if opts.text_augment:
                    out.update(dict.fromkeys(r for p in drawn for r in rewrites(p, category, part)))
    return list(out)
