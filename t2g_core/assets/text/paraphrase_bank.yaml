# Rule-based paraphrases of "Grasp the [part] of the [category]" (the paper's
# personalised, semi-automatic prompts). Read by t2g_core/text/paraphrase.py.
#
# A phrasing = wrapper(pattern(verb, part word, category word)).
# train: train patterns x train verbs x train words x train wrappers.
# heldout: heldout patterns x every verb, word and wrapper; so held-out
# patterns, verbs, wrappers and words never appear in a training prompt
# (about a quarter of the patterns are held out).
# {cat_s} is the possessive of the category word ("mug's", "scissors'").

# Imperative patterns take any wrapper; statements only the statement wrappers.
patterns:
  train:
    imperative:
      - "{verb} the {part} of the {cat}"
      - "{verb} the {cat_s} {part}"
      - "{verb} the {cat} by its {part}"
      - "{verb} the {cat} by the {part}"
      - "{verb} the {cat} at the {part}"
      - "{verb} the {cat} at its {part}"
      - "{verb} the {part} on the {cat}"
      - "{verb} the {cat} with your hand on the {part}"
      - "{verb} the {cat} around the {part}"
      - "{verb} the {cat} so that your fingers wrap the {part}"
      - "use the {part} to {verb} the {cat}"
    statement:
      - "the {cat}: {verb} it by the {part}"
      - "the {part} of the {cat} is what you {verb}"
  heldout:
    imperative:
      - "make sure you {verb} the {cat} by its {part}"
      - "{verb} the {cat}, holding it at the {part}"
      - "{verb} the {cat} and keep your hand on the {part}"
    statement:
      - "the {part} is where you should {verb} the {cat}"
      - "it is the {cat_s} {part} that you {verb}"

verbs:
  train: [grasp, hold, pick up, grab, take, lift, grip, get hold of]
  heldout: [seize, clutch, take hold of, hang on to]

wrappers:
  train:
    imperative: ["{}", "please {}", "{}, please", "could you {}?", "can you {}?", "I need you to {}", "go ahead and {}", "now {}"]
    statement: ["{}", "{}, please"]
  heldout:
    imperative: ["I'd like you to {}", "would you {}?", "kindly {}", "would you be so kind as to {}?"]
    statement: ["{}, thanks", "remember: {}"]

# Words that the taxonomy lists for a part in general but that read oddly for
# this category; never used in its paraphrases.
not_for:
  mug: {handle: [haft, hilt, helve, holder]}
  frying_pan: {handle: [hilt, helve, haft], pan: [basin, pot]}
  spatula: {handle: [hilt, helve, haft], head: [striking head, face]}
  ladle: {handle: [hilt, helve, haft], bowl: [basin]}
  screwdriver: {handle: [hilt, helve]}
  knife: {handle: [helve]}
  hammer: {handle: [hilt]}
  flashlight: {head: [striking head, working end], body: [container, belly]}
  pump_dispenser: {body: [bottle]}
  wine_glass: {bowl: [basin, scoop]}

# Rewrites of training prompts (t2g_core/text/augment.py): a generic noun for the
# object, and clauses that name no part before or after the request. None of
# these words is a held-out verb, wrapper or pattern (tests/text/test_augment.py).
augment:
  generic_objects: [object, thing, item]
  prefixes: ["Gently,", "Carefully,", "Quickly,", "Okay,", "Robot,", "With one hand,", "Using your right hand,",
             "Using your left hand,", "When you are ready,", "For the next step,", "Slowly,"]
  suffixes: [gently, carefully, with one hand, for me, right away, if you can, without dropping it, firmly,
             slowly, and lift it up, from the table, and bring it over here]
