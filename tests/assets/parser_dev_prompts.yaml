# A development set of free grasp phrasings, written for tuning the prompt
# reader (the word parser and the meaning match behind it). It is separate from
# the frozen evaluation set (t2g_core/assets/eval/free_prompts.yaml), which the
# reader is never tuned on. parts: per category key, per part key, phrasings
# of that part; no_part: per category key, phrasings naming a part the object
# does not have, which the reader must not answer with one of its parts.
parts:
  mug:
    body:
      - hold the mug where the coffee is
      - wrap your hand around the cup part of the mug
      - take the mug by the round side
      - grab the mug around its middle
      - hold the mug by the part that holds the tea
      - pick the mug up by its outside wall
    handle:
      - hook a finger through the mug's loop
      - take the mug by the ear
      - grab the little ring on the side of the mug
      - pick up the mug by the bit you put your fingers through
      - hold the mug by the curved piece sticking out
      - lift the mug using the side loop
  bottle:
    body:
      - hold the bottle where the water is
      - grab the bottle around its widest part
      - take the bottle by the main part
      - wrap your fingers round the bottle's belly
      - pick up the bottle by the big round section
      - hold the bottle low down
    neck:
      - hold the bottle by the narrow part under the top
      - grab the bottle just below the cap, where it gets thin
      - take the bottle at its throat
      - pinch the slim section of the bottle near the opening
      - lift the bottle by the skinny part
      - hold the bottle where it narrows
    cap:
      - twist the lid of the bottle
      - pinch the bottle's top
      - grab the screw top of the bottle
      - hold the bottle by the thing that closes it
      - take the bottle by the cover on top
      - unscrew the bottle, hold the closure
  knife:
    blade:
      - hold the knife by the sharp part
      - pinch the knife's cutting edge side
      - take the knife by the metal part
      - grab the knife on the flat of the steel
      - hold the knife where it cuts
      - pick the knife up by the pointy end
    handle:
      - hold the knife by the grip so you can cut
      - take the knife by the hilt
      - grab the knife's wooden part
      - hold the knife where your hand goes when slicing
      - pick up the knife by the end that isn't sharp
      - hold the knife by its butt
  scissors:
    blades:
      - hold the scissors by the sharp ends
      - pinch the cutting part of the scissors
      - take the scissors by the closed tips
      - grab the scissors at the metal jaws
      - hold the scissors by the part that cuts paper
      - pick the scissors up by the pointed end
    handles:
      - put your fingers in the scissors' finger holes
      - hold the scissors by the rings
      - take the scissors by the loops
      - grab the scissors at the plastic grips
      - hold the scissors where you'd put your thumb to cut
      - pick up the scissors by the bows
  hammer:
    head:
      - hold the hammer by the heavy metal end
      - grab the hammer at the striking part
      - take the hammer by the claw end
      - hold the hammer right at the top where it hits the nail
      - pick up the hammer by the iron part
      - pinch the hammer's face
    handle:
      - hold the hammer by the shaft to swing it
      - grab the hammer by its wooden stick
      - take the hammer by the long part
      - hold the hammer at the end you swing it from
      - grip the hammer's haft
      - pick up the hammer by the helve
  frying_pan:
    pan:
      - hold the frying pan by the part you cook in
      - grab the frying pan at its rim
      - take the skillet by the round dish
      - hold the frying pan by the edge of the cooking surface
      - pick up the frying pan by the bowl where the eggs go
      - grab the pan at the flat round part
    handle:
      - hold the frying pan by the long handle
      - grab the skillet by the part that stays cool
      - take the frying pan by its stick
      - hold the pan where you'd hold it to flip a pancake
      - pick up the frying pan by the grip
      - grab the skillet's arm
  screwdriver:
    shaft:
      - hold the screwdriver by the metal rod
      - pinch the screwdriver near the tip
      - take the screwdriver by the steel part
      - grab the screwdriver at the thin bit that goes in the screw
      - hold the screwdriver by the bit
      - pick up the screwdriver by its blade
    handle:
      - hold the screwdriver by the fat part you twist
      - grab the screwdriver's grip
      - take the screwdriver by the plastic end
      - hold the screwdriver where your palm goes
      - pick up the screwdriver by the thick end
      - grip the screwdriver by its handle to turn it
  pump_dispenser:
    pump_head:
      - press the top of the soap dispenser
      - push down on the pump
      - hold the dispenser by the nozzle
      - grab the soap pump at the part you press
      - take the dispenser by the spout on top
      - pinch the lotion bottle's pump
    body:
      - hold the soap dispenser by the bottle
      - grab the dispenser around the container
      - take the pump bottle by its base part where the soap is
      - hold the dispenser by the main body
      - pick up the lotion dispenser by the reservoir
      - wrap your hand around the dispenser's tank
  wine_glass:
    bowl:
      - hold the wine glass by the cup
      - grab the wine glass where the wine goes
      - take the glass by the round top part
      - cradle the goblet's bowl
      - hold the wine glass at the part you drink from
      - pick up the wine glass by its chalice
    stem:
      - hold the wine glass by the thin stalk
      - pinch the wine glass by the leg
      - take the wine glass by the skinny middle
      - hold the glass by the narrow column between top and foot
      - grab the goblet's stem so the wine stays cool
      - pick up the wine glass by its slender part
    base:
      - hold the wine glass by the foot
      - grab the wine glass at the bottom disc
      - take the glass by the flat round bottom
      - pinch the glass where it stands on the table
      - hold the goblet by its base plate
      - pick up the wine glass from the bottom
  flashlight:
    head:
      - hold the flashlight by the end with the bulb
      - grab the torch at the lens
      - take the flashlight by the wide part where the light comes out
      - hold the flashlight by its lamp end
      - pick up the torch by the front
      - grab the flashlight at the reflector
    body:
      - hold the flashlight by the tube
      - grab the torch by the barrel where the batteries go
      - take the flashlight by its long part
      - hold the flashlight by the grip to point it
      - pick up the torch by the battery tube
      - hold the flashlight by the shaft
  spatula:
    head:
      - hold the spatula by the flat end
      - grab the turner by the blade
      - take the spatula by the part that flips the food
      - hold the spatula at its wide flat part
      - pick up the spatula by the scraper
      - pinch the spatula's paddle
    handle:
      - hold the spatula by the long handle
      - grab the spatula by the part you hold while cooking
      - take the turner by its stick
      - hold the spatula by the end away from the food
      - pick up the spatula by the grip
      - grab the spatula's shaft
  ladle:
    bowl:
      - hold the ladle by the scoop
      - grab the ladle at the cup end
      - take the ladle by the part that holds the soup
      - hold the ladle by its dipper
      - pick up the ladle by the round deep end
      - pinch the ladle's bowl
    handle:
      - hold the ladle by the long stick
      - grab the ladle by its handle to serve soup
      - take the ladle by the end you hold
      - hold the ladle by the shaft
      - pick up the ladle by the hooked end
      - grab the ladle's grip
no_part:
  mug:
    - grasp the wheel of the mug
    - hold the mug by its antenna
    - take the mug by the zipper
  bottle:
    - grab the bottle by the tail
    - hold the bottle by its wheels
  knife:
    - hold the knife by the lens
    - take the knife by its pedal
  hammer:
    - grab the hammer by the strap
    - hold the hammer by its keyboard
  frying_pan:
    - take the frying pan by the propeller
  screwdriver:
    - hold the screwdriver by the wick
  wine_glass:
    - grab the wine glass by the trigger
  flashlight:
    - hold the flashlight by its saddle
  spatula:
    - take the spatula by the hinge pin
  ladle:
    - hold the ladle by its button
