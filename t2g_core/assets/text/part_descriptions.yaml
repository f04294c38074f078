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
    - the big cylinder with the drink inside
    - the side without the loop
  handle:
    - the loop on its side
    - the ring you put your fingers through
    - the curved piece that sticks out at the side
    - the ear on the side
    - the small arch you hook a finger into
bottle:
  body:
    - the wide part that holds the liquid
    - the main container
    - its large round lower section
    - the belly of the bottle
    - the fat lower half with the label
    - the bulk of it, near the bottom
  neck:
    - the narrow part below the top
    - the thin section near the opening
    - where it narrows towards the mouth
    - the slim throat under the lid
    - the slender tube just under the lid
  cap:
    - the lid that closes it
    - the screw top
    - the cover on the very top
    - the closure you twist off
    - the small top you unscrew
knife:
  blade:
    - the sharp part that cuts
    - the metal cutting edge
    - the flat steel with the point
    - the sharp edge for slicing
    - the steel that does the cutting
  handle:
    - the part your hand holds when cutting
    - the end that is not sharp
    - the grip of wood or plastic
    - the safe end you hold
scissors:
  blades:
    - the sharp parts that cut
    - the metal jaws with the points
    - the closed tips
    - the pointed cutting end
    - the two sharp edges that close on paper
  handles:
    - the finger holes
    - the rings for thumb and fingers
    - the plastic loops you squeeze
    - the holes for the thumb and fingers
hammer:
  head:
    - the heavy metal end that strikes
    - the part that hits the nail
    - the iron block with the claw
    - the heavy top you strike with
  handle:
    - the long stick you swing it by
    - the wooden shaft
    - the end your hand holds to swing
    - the long grip below the head
frying_pan:
  pan:
    - the round dish you cook in
    - the flat cooking surface and its rim
    - the part where the food goes
    - the shallow bowl the eggs cook in
  handle:
    - the long arm sticking out
    - the part that stays cool while cooking
    - the stick you hold to flip food
    - the long grip far from the heat
screwdriver:
  shaft:
    - the thin metal rod
    - the steel tip that goes into the screw
    - the long narrow bit
    - the thin steel rod with the tip
  handle:
    - the thick part you twist
    - the grip where your palm goes
    - the fat plastic end
    - the chunky grip you turn
pump_dispenser:
  pump_head:
    - the part you press down
    - the nozzle on top
    - the spout the soap comes out of
    - the button on top you push
  body:
    - the container that holds the soap
    - the bottle below the pump
    - the main tank
    - the lower bottle full of soap
wine_glass:
  bowl:
    - the cup at the top that holds the wine
    - the round part you drink from
    - the chalice
    - the round top that holds the drink
  stem:
    - the thin stalk between the cup and the foot
    - the slender leg in the middle
    - the narrow column
    - the long thin part in the middle
  base:
    - the flat foot it stands on
    - the disc at the bottom
    - the bottom plate on the table
    - the wide flat bottom
flashlight:
  head:
    - the end where the light comes out
    - the wide front with the lens and bulb
    - the lamp end with the reflector
    - the front end that shines
  body:
    - the tube that holds the batteries
    - the long barrel you hold to point it
    - the grip behind the lamp
    - the long handle part with the batteries
spatula:
  head:
    - the flat end that flips the food
    - the wide blade for turning and scraping
    - the paddle at the end
    - the wide flat end that slides under food
  handle:
    - the long stick you hold while cooking
    - the end away from the food
    - the grip
    - the thin long end you hold
ladle:
  bowl:
    - the deep round scoop that holds the soup
    - the cup at the end
    - the dipper
    - the deep round end that dips into the pot
  handle:
    - the long stick you hold to serve
    - the shaft with the hooked end
    - the grip
    - the long thin part you hold
