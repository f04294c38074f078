# What each graspable part is and does, in plain words: the prompt reader
# matches a prompt against these by meaning (sentence embeddings) when no word
# of it names a part. Read by t2g_core/text/part_meaning.py. Per category key,
# per part key: short descriptions that complete "grasp the <object> by ...".
mug:
  body:
    - the part that holds the drink
    - the round cup itself
    - the outside of the cup
    - its middle, around the container
    - the wall around the coffee or tea
  handle:
    - the loop on its side
    - the ring you put your fingers through
    - the curved piece that sticks out at the side
    - the ear on the side
bottle:
  body:
    - the wide part that holds the liquid
    - the main container
    - its large round lower section
    - the belly of the bottle
  neck:
    - the narrow part below the top
    - the thin section near the opening
    - where it narrows towards the mouth
    - the slim throat under the lid
  cap:
    - the lid that closes it
    - the screw top
    - the cover on the very top
    - the closure you twist off
knife:
  blade:
    - the sharp part that cuts
    - the metal cutting edge
    - the flat steel with the point
  handle:
    - the part your hand holds when cutting
    - the end that is not sharp
    - the grip of wood or plastic
scissors:
  blades:
    - the sharp parts that cut
    - the metal jaws with the points
    - the closed tips
  handles:
    - the finger holes
    - the rings for thumb and fingers
    - the plastic loops you squeeze
hammer:
  head:
    - the heavy metal end that strikes
    - the part that hits the nail
    - the iron block with the claw
  handle:
    - the long stick you swing it by
    - the wooden shaft
    - the end your hand holds to swing
frying_pan:
  pan:
    - the round dish you cook in
    - the flat cooking surface and its rim
    - the part where the food goes
  handle:
    - the long arm sticking out
    - the part that stays cool while cooking
    - the stick you hold to flip food
screwdriver:
  shaft:
    - the thin metal rod
    - the steel tip that goes into the screw
    - the long narrow bit
  handle:
    - the thick part you twist
    - the grip where your palm goes
    - the fat plastic end
pump_dispenser:
  pump_head:
    - the part you press down
    - the nozzle on top
    - the spout the soap comes out of
  body:
    - the container that holds the soap
    - the bottle below the pump
    - the main tank
wine_glass:
  bowl:
    - the cup at the top that holds the wine
    - the round part you drink from
    - the chalice
  stem:
    - the thin stalk between the cup and the foot
    - the slender leg in the middle
    - the narrow column
  base:
    - the flat foot it stands on
    - the disc at the bottom
    - the bottom plate on the table
flashlight:
  head:
    - the end where the light comes out
    - the wide front with the lens and bulb
    - the lamp end with the reflector
  body:
    - the tube that holds the batteries
    - the long barrel you hold to point it
    - the grip behind the lamp
spatula:
  head:
    - the flat end that flips the food
    - the wide blade for turning and scraping
    - the paddle at the end
  handle:
    - the long stick you hold while cooking
    - the end away from the food
    - the grip
ladle:
  bowl:
    - the deep round scoop that holds the soup
    - the cup at the end
    - the dipper
  handle:
    - the long stick you hold to serve
    - the shaft with the hooked end
    - the grip
