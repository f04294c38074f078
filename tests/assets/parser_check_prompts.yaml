# A second development set of free grasp phrasings, written after the prompt
# reader had been tuned on parser_dev_prompts.yaml, to check that what was
# tuned there carries over to phrasings it was not tuned on. Like the first
# set it is separate from the frozen evaluation set
# (t2g_core/assets/eval/free_prompts.yaml). Same layout: parts per category
# key and part key; no_part phrasings name a part the object does not have.
parts:
  mug:
    body:
      - hold the mug by the side without the handle
      - cup the mug in your palm
      - grab the mug around the part with the drink in it
      - take the mug by the main cylinder
      - hold the coffee mug by its round wall
    handle:
      - pick the mug up by the grip on its side
      - put your fingers through the mug's hoop
      - hold the mug by the part that sticks out sideways
      - lift the cup with the little arch on the side
      - take the mug by the thing you hook your finger in
  bottle:
    body:
      - hold the bottle around the part with the label
      - grab the bottle at the bottom half
      - wrap your hand around the fat part of the bottle
      - take the water bottle by its container part
      - hold the bottle by the lower part where the drink sits
    neck:
      - hold the bottle by the thin bit under the lid
      - grab the bottle where it gets narrow near the top
      - take the bottle by the part between the body and the cap
      - pinch the bottle's slender top section
      - lift the bottle by the narrow tube at the top
    cap:
      - hold the bottle by its lid
      - grab the bottle top you unscrew
      - pinch the bottle's stopper
      - take the bottle by the plastic top that closes it
      - hold the bottle at the very tip, on the cap
  knife:
    blade:
      - hold the knife by the sharp bit
      - take the knife by the cutting part
      - pinch the flat metal of the knife
      - grab the knife by its edge
      - hold the kitchen knife by the steel
    handle:
      - hold the knife by the grip
      - take the knife by the part you hold when you chop
      - grab the knife by the wooden end
      - pick up the knife by the safe end
      - hold the knife where your fingers wrap when cutting
  scissors:
    blades:
      - hold the scissors by the sharp end
      - pinch the scissors at the cutting edges
      - take the scissors by the closed points
      - grab the scissors by the metal part that cuts
      - hold the shears by the blade end
    handles:
      - put your fingers in the scissors' holes
      - hold the scissors by the rings
      - take the scissors by the finger loops
      - grab the scissors where your thumb goes
      - hold the scissors by the plastic grips
  hammer:
    head:
      - hold the hammer by the heavy end
      - grab the hammer by the metal block on top
      - take the hammer by the part that hits the nail
      - pinch the hammer at its striking face
      - hold the hammer by the claw end
    handle:
      - hold the hammer by the long wooden part
      - grab the hammer by its grip
      - take the hammer at the end you hold to swing
      - pick up the hammer by the shaft
      - hold the hammer by the stick part
  frying_pan:
    pan:
      - hold the frying pan by the rim
      - grab the skillet by the flat round part
      - take the pan by the cooking surface
      - hold the frying pan by the edge of the dish
      - pick up the frying pan by the part the food sits in
    handle:
      - hold the frying pan by the long handle
      - grab the skillet by its grip
      - take the frying pan by the stick on the side
      - hold the pan by the end far from the food
      - pick up the frying pan by the part that sticks out
  screwdriver:
    shaft:
      - hold the screwdriver by the metal rod
      - pinch the screwdriver near the tip
      - take the screwdriver by the thin steel part
      - grab the screwdriver by the shank
      - hold the screwdriver by the part that goes in the screw
    handle:
      - hold the screwdriver by the grip
      - take the screwdriver by the chunky part
      - grab the screwdriver where you twist it
      - hold the screwdriver by the rubber handle
      - pick up the screwdriver by its fat end
  pump_dispenser:
    pump_head:
      - press the top of the soap dispenser
      - hold the pump dispenser by the nozzle
      - grab the soap pump by the button you push
      - take the dispenser by the head on top
      - pinch the lotion pump's spout
    body:
      - hold the soap dispenser by the bottle part
      - grab the pump dispenser around the container
      - take the dispenser by the part that holds the soap
      - wrap your hand around the pump bottle's base
      - hold the lotion pump by its main body
  wine_glass:
    bowl:
      - hold the wine glass by the cup
      - grab the wine glass around the round part on top
      - take the glass by the part that holds the drink
      - cup the wine glass's bowl in your hand
      - hold the champagne glass at the top part
    stem:
      - hold the wine glass by the thin stalk
      - pinch the wine glass by the stem
      - take the glass by the narrow middle part
      - grab the wine glass by the long thin bit
      - hold the wine glass between the bowl and the foot
    base:
      - hold the wine glass by the foot
      - grab the wine glass at the flat bottom
      - take the glass by the disc it stands on
      - pinch the wine glass's base plate
      - hold the wine glass at the bottom
  flashlight:
    head:
      - hold the flashlight by the lens end
      - grab the torch at the end that shines
      - take the flashlight by the lamp part
      - hold the flashlight by the bulb end
      - pick up the torch by its front
    body:
      - hold the flashlight by the tube
      - grab the torch by the part with the batteries
      - take the flashlight by its barrel
      - hold the flashlight by the handle part
      - grip the torch along its long body
  spatula:
    head:
      - hold the spatula by the flat blade
      - grab the spatula by the part that slides under food
      - take the spatula by the wide end
      - pinch the turner's paddle
      - hold the spatula at the flipping end
    handle:
      - hold the spatula by the grip
      - take the spatula by the long stick
      - grab the spatula by the end you hold
      - hold the turner by its handle
      - pick up the spatula by the thin end
  ladle:
    bowl:
      - hold the ladle by the cup
      - grab the ladle by the scoop
      - take the ladle by the deep round part
      - hold the ladle at the end that goes in the pot
      - pinch the ladle's bowl
    handle:
      - hold the ladle by the long handle
      - grab the ladle by the stick
      - take the ladle by the end away from the soup
      - hold the soup ladle by its grip
      - pick up the ladle by the long thin part
no_part:
  mug:
    - hold the mug by its lid
    - grab the mug by the spout
  bottle:
    - hold the bottle by its handle
    - grab the bottle by the trigger
  knife:
    - hold the knife by its wheels
  hammer:
    - hold the hammer by the blade
  wine_glass:
    - grab the wine glass by its handle
  flashlight:
    - hold the flashlight by its cap
  spatula:
    - hold the spatula by the bowl
