# Free phrasings: how people ask for a part in their own words.
#
# FROZEN test asset of `t2g eval` (rows Ours_personalised and
# Ours_personalised_raw). Written by hand, once, without reading the prompt
# parser's vocabulary or the paraphrase bank, and never used to tune either:
# no word list, synonym or pattern may be added to the parser because a line
# here failed. Changing a line changes what those rows measure; add a new file
# instead and say so in the model card.
#
# category key -> part key -> phrasings (taxonomy keys of t2g_core/domain/taxonomy.py).
mug:
  body:
    - hold the cup itself, not the handle
    - wrap your hand around the mug
    - pick up my coffee mug from the side
    - take the mug around its middle
    - I'd like you to hold this mug by the cylinder part
    - can you grab the mug's outer wall?
  handle:
    - pick the mug up by its handle
    - hook your fingers through the mug's handle
    - grab the cup by the little loop on its side
    - hold the coffee mug by the handle please
    - take my tea mug by the handle so the rim stays clean
    - lift the mug using its handle
bottle:
  body:
    - hold the bottle around the middle
    - grab the water bottle in your fist
    - take the bottle by its main section
    - wrap your fingers around the body of the bottle
    - pick up the bottle by the wide part
    - hold this bottle where the label is
  neck:
    - hold the bottle by the neck
    - grab the bottle just under the lid
    - take the bottle by its narrow top section
    - pinch the neck of the water bottle
    - pick the bottle up by its thin neck
    - hold the bottle near the opening
  cap:
    - grab the cap of the bottle
    - hold the bottle's lid
    - take the bottle by the screw cap
    - pinch the top of the bottle, the cap
    - twist the cap of the bottle off
    - pick the bottle up by its lid
knife:
  blade:
    - hold the knife by the blade, carefully
    - pinch the flat of the knife blade
    - pass me the knife holding its blade
    - take the knife by the metal part
    - grab the blade of the kitchen knife
    - hold the knife near the cutting edge
  handle:
    - hold the knife by its handle
    - grip the knife handle like you're going to cut
    - take the knife by the grip
    - pick up the kitchen knife by the handle
    - I want to hold the knife by the handle to slice bread
    - grab the knife's handle
scissors:
  blades:
    - hold the scissors by the blades
    - pass the scissors closed, holding the blades
    - take the scissors by the pointy end
    - grab the scissors by their blades so the handles face me
    - pinch the closed blades of the scissors
    - hold the scissors at the cutting end
  handles:
    - put your fingers in the scissor handles
    - hold the scissors by the finger holes
    - grab the handles of the scissors
    - take the scissors by the rings
    - pick up the scissors by the grips
    - hold the scissors the way you cut paper
hammer:
  head:
    - hold the hammer by its head
    - grab the metal head of the hammer
    - take the hammer by the heavy end
    - pick up the hammer at the top, the head
    - hold the hammer head
    - grasp the hammer's striking end
  handle:
    - hold the hammer by the handle
    - grip the hammer's handle to hit a nail
    - take the hammer by the wooden shaft
    - grab the hammer handle near the end
    - pick up the hammer by its grip
    - swing-ready grip on the hammer handle
frying_pan:
  pan:
    - hold the frying pan by the pan itself
    - grab the rim of the skillet
    - take the pan by its round part
    - hold the frying pan by the edge of the pan
    - pick the skillet up by the dish
    - grasp the pan's bowl, not the handle
  handle:
    - hold the frying pan by the handle
    - grab the skillet's handle
    - take the pan by the long handle
    - pick up the frying pan by its grip
    - hold the pan's handle like you're cooking
    - lift the frying pan by the handle
screwdriver:
  shaft:
    - hold the screwdriver by the shaft
    - pinch the metal rod of the screwdriver
    - take the screwdriver by its shank
    - grab the screwdriver near the tip
    - hold the screwdriver's metal stick
    - grasp the screwdriver by the steel part
  handle:
    - hold the screwdriver by the handle
    - grip the screwdriver's handle to turn a screw
    - take the screwdriver by the grip
    - grab the handle of the screwdriver
    - pick the screwdriver up by its plastic handle
    - hold the screwdriver like you're going to use it
pump_dispenser:
  pump_head:
    - press the pump on the soap dispenser
    - grab the pump head of the dispenser
    - hold the soap bottle by the pump
    - put your hand on the pump top of the dispenser
    - take the dispenser by the nozzle
    - push down on the lotion pump
  body:
    - hold the soap dispenser by the bottle
    - grab the dispenser's body
    - take the pump bottle around the middle
    - wrap your hand around the lotion bottle, not the pump
    - pick up the soap dispenser by its container
    - hold the dispenser by the body
wine_glass:
  bowl:
    - hold the wine glass by the bowl
    - grab the glass by the cup part
    - cup the bowl of the wine glass
    - take the wine glass around the top
    - hold the glass where the wine goes
    - pick the wineglass up by its bowl
  stem:
    - hold the wine glass by the stem
    - pinch the stem of the glass
    - take the wine glass by its thin stem
    - grab the glass by the stalk
    - hold the wine glass the proper way, by the stem
    - pick the wine glass up by the stem so it stays cold
  base:
    - hold the wine glass by the base
    - grab the foot of the wine glass
    - take the glass by its bottom disc
    - pinch the base of the wine glass
    - pick up the wineglass by the foot
    - hold the glass at its base
flashlight:
  head:
    - hold the flashlight by the head
    - grab the torch by the lamp end
    - take the flashlight by its wide front
    - hold the flashlight's head where the light comes out
    - pick up the torch by the head
    - grasp the front of the flashlight
  body:
    - hold the flashlight by the body
    - grip the flashlight's barrel
    - take the torch by the handle part
    - grab the flashlight around the tube
    - hold the flashlight like you're pointing it
    - pick up the flashlight by its body
spatula:
  head:
    - hold the spatula by the blade
    - grab the flat end of the spatula
    - take the spatula by its head
    - pinch the spatula's flipper
    - pick up the turner by the flat part
    - hold the spatula at the wide end
  handle:
    - hold the spatula by the handle
    - grip the spatula's handle to flip pancakes
    - take the spatula by the grip
    - grab the handle of the spatula
    - pick up the turner by its handle
    - hold the spatula like you're cooking
ladle:
  bowl:
    - hold the ladle by the bowl
    - grab the ladle's scoop
    - take the ladle by the cup end
    - hold the round part of the ladle
    - pick up the ladle by its head
    - grasp the deep spoon part of the ladle
  handle:
    - hold the ladle by the handle
    - grip the ladle's long handle to serve soup
    - take the ladle by the grip
    - grab the handle of the ladle
    - pick up the ladle by its handle
    - hold the ladle like you're serving
