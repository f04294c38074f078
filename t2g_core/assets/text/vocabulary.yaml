# Words for objects and parts beyond t2g_core/data/taxonomy.py (which stays the
# source of truth for category and part keys). Read by t2g_core/text/vocabulary.py.

# Word forms the Snowball stemmer cannot relate to their base form.
irregular_words:
  knives: knife
  drank: drink
  drunk: drink
  gave: give
  given: give
  brought: bring
  took: take
  taken: take
  held: hold
  lit: light
  ate: eat
  eaten: eat
  hung: hang
  fed: feed
  threw: throw
  thrown: throw
  caught: catch
  struck: strike
  stuck: stick
  began: begin
  spilt: spill
  ground: grind
  made: make
  leaves: leaf
  halves: half
  loaves: loaf
  shelves: shelf

# More names for a category (the taxonomy's display form and synonyms are implied).
category_synonyms:
  mug: [coffee cup, tea mug, beer mug, travel mug, espresso cup, cuppa]
  bottle: [plastic bottle, glass bottle, wine bottle, beer bottle, milk bottle, juice bottle, sports bottle, drink bottle, jug]
  knife: [paring knife, bread knife, steak knife, carving knife, butter knife, chef's knife, cook's knife, utility knife, pocket knife, cleaver, santoku]
  scissors: [pair of shears, kitchen scissors, paper scissors, snips, clippers]
  hammer: [sledgehammer, sledge hammer, ball peen hammer, rubber mallet, meat mallet, gavel]
  frying_pan: [fry pan, frying-pan, cast iron pan, non-stick pan, nonstick pan, griddle pan, omelette pan]
  screwdriver: [phillips, flathead, screw-driver, philips screwdriver, flat head screwdriver]
  pump_dispenser: [soap pump, lotion pump, hand soap, sanitizer bottle, sanitiser bottle, shampoo bottle, hand wash, handwash]
  wine_glass: [wineglass, champagne glass, champagne flute, flute, chalice, wine cup]
  flashlight: [torchlight, penlight, pocket torch, electric torch, lamp, headlamp]
  spatula: [fish slice, pancake turner, egg turner, fish turner, burger flipper]
  ladle: [soup spoon, serving spoon]

# Words for a part that only make sense for one category (generic ones are in the taxonomy).
category_part_synonyms:
  mug:
    body: [outside, rim]
    handle: [ear, loop]
  bottle:
    body: [middle, label, bottom, main part, wide part, widest part, lower part, bottom part]
    neck: [top part, narrow part, mouth, thin part, skinny part, narrow section, shoulder]
    cap: [screw top, cork]
  knife:
    blade: [tip, point, sharp part, sharp side, metal part, business end, steel, cutting part, pointy end, sharp edge]
    handle: [grip end, wooden part, butt, back end]
  scissors:
    blades: [tips, points, sharp ends, metal part, pointy end, cutting part, cutting edges]
    handles: [holes, finger grips, handle, grip]
  hammer:
    head: [claw, metal end, metal part, heavy end, striking end, striking part, hitting end]
    handle: [wooden part, shaft, grip end, long part, stick]
  frying_pan:
    pan: [rim, round part, bottom, cooking part, dish, cooking area]
    handle: [long handle, stick, arm, long part]
  screwdriver:
    shaft: [metal part, blade, tip end, business end, thin part, thin bit, metal rod]
    handle: [grip end, plastic part]
  pump_dispenser:
    pump_head: [top, spout, plunger, button, pump nozzle, pusher]
    body: [bottle, container, reservoir, lower part, tank, main part]
  wine_glass:
    bowl: [top, glass part, rim, round part]
    stem: [thin part, narrow part, middle, slender part, column]
    base: [bottom, foot, footing, plate]
  flashlight:
    head: [lens, bulb, light end, front, lamp end, beam end]
    body: [handle, grip, tube, barrel, battery tube, shaft, long part]
  spatula:
    head: [blade, flat part, paddle, flat end, scraper]
    handle: [grip end, long part, shaft, stick]
  ladle:
    bowl: [scoop, cup, head, spoon part, deep part, deep end, round end]
    handle: [long handle, grip end, stick, long part]

# A category named right after these words is where something goes, not what
# the hand holds ("pour water into the glass").
destination_words: [into, onto]

# A part or category named within a few words after these is excluded
# ("not by the blade").
negation_words: [not, never, avoid, without, except, dont, instead of, rather than, other than, away from, apart from,
  far from]

# A single-word part name after a word of "verb_before" or before a
# determiner is a verb ("that you grip", "handle the knife").
verb_before: [you, to, i, we, they, please, will, can, could, should, must, would, dont]
# A single-word part name followed by one of these is a verb ("handle the knife").
determiners: [the, a, an, it, this, that, these, those, my, your, his, her, their, our, them, him, me, some, any]

# A part named right after one of these words (determiners may come between)
# is a landmark, not the part to hold: "the thin bit under the lid" of a
# bottle is its neck. Kinds: below, above, between (with "and" before the
# second part). "Near" is no such word: "near the tip" of a screwdriver is on
# its shaft, the part that has the tip.
relation_words:
  below: [below, under, underneath, beneath, lower than]
  above: [above, higher than]
  between: [between, in between]
# Words for the hand: "below" or "above" right after one of them says where
# the hand goes on the part ("fingers under the handle"), so that part is no
# landmark.
contact_words: [hand, finger, thumb, palm, fingertip, knuckle]

# The parts of a category from its top to its bottom as it stands in use, for
# the categories of three or more parts: "below the cap" of a bottle is its
# neck. (A two-part object's landmark leaves the other part.)
part_order:
  bottle: [cap, neck, body]
  wine_glass: [bowl, stem, base]
