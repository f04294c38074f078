# Knowledge base of the offline task parser (t2g_core/tasks/offline.py):
# which activities and objects a task sentence mentions, and which part of
# which object the hand then grasps. Categories and parts are taxonomy keys
# (t2g_core/data/taxonomy.py); a load-time check rejects any other.
#
# Phrases are matched on word stems, so "cutting", "cuts" and "cut" are one
# word. "a|b" lists alternatives for one word; "*" is a gap of up to four
# words ("hand * over" finds "hand the knife over").

# The part grasped to use an object for what it is made for; used when the
# task implies an object (by the things it names) but no activity below.
use_parts:
  mug: handle
  bottle: body
  knife: handle
  scissors: handles
  hammer: handle
  frying_pan: handle
  screwdriver: handle
  pump_dispenser: pump_head
  wine_glass: stem
  flashlight: body
  spatula: handle
  ladle: handle
use_why: "using the {category}: grasp its {part}"

# The part grasped to move an object (put away, carry, store): its body, not
# the part it is used by. Containers are carried by their body, tools by
# their handle (the blade, head or shaft is the working end).
carry_parts:
  mug: body
  bottle: body
  knife: handle
  scissors: handles
  hammer: handle
  frying_pan: handle
  screwdriver: handle
  pump_dispenser: body
  wine_glass: bowl
  flashlight: body
  spatula: handle
  ladle: handle

# Words before a named part that mean "this is where the hand goes".
grasp_cues: [grasp, grab, hold, take, pick, seize, clutch, grip, by, at, touch, lift, carry, catch, hang on, get hold]

# priority: when several activities are found, the highest decides the part
# (handing over beats what the receiver will do with the object).
# parts: category -> part, or the name of a table above (use_parts,
# carry_parts). weights: how strongly the activity implies a category
# (default 1). moves: true for activities that move the object itself, so a
# thing they act on ("hand me the apple") is the object held, not a tool's work.
activities:
  handover:
    priority: 30
    moves: true
    why: "handing the {category} over: the giver holds the {part} so the receiver can take the other end"
    phrases:
      - "hand|pass|give|bring|fetch|get|take|deliver|offer|toss|lend|return * me|him|her|them|us|someone|somebody|anyone|anybody|person|friend|guest|colleague|coworker|partner|child|kid|son|daughter|wife|husband|mom|mum|dad|chef|cook|customer|visitor|neighbour|neighbor|helper|assistant|nurse|surgeon|doctor|boss|teacher|student|grandma|grandpa|brother|sister|receiver|recipient|user"
      - "hand|pass|give * to|over|across|along"
      - "bring|fetch * over|here"
      - "hand over"
      - "hand off"
      - "handover"
      - "handoff"
      - "can|could|may i have"
      - "let me have"
      - "fetch"
      - "pass * around"
    parts:
      knife: blade
      scissors: blades
      hammer: head
      screwdriver: shaft
      mug: body
      bottle: body
      frying_pan: pan
      pump_dispenser: body
      wine_glass: bowl
      flashlight: head
      spatula: head
      ladle: bowl

  twist_open:
    priority: 25
    why: "opening or closing the {category}: grasp its {part} and twist"
    phrases:
      - "open"
      - "reopen"
      - "uncap"
      - "recap"
      - "unscrew"
      - "unseal"
      - "reseal"
      - "close"
      - "shut"
      - "seal"
      - "twist|pop|crack|screw|unscrew|pull * off|open|on|shut"
      - "tighten"
      - "loosen"
      - "unstopper"
      - "uncork"
    parts:
      bottle: cap
      pump_dispenser: pump_head

  turn_screw:
    priority: 20
    why: "driving screws: grasp the {category} by its {part}"
    phrases:
      - "screw|unscrew|tighten|loosen|undo|drive|fasten"
      - "screw in"
      - "assemble"
      - "disassemble"
      - "take * apart"
      - "put * together"
      - "pry|prise|prize|lever * open|off|out|up"
      - "pry|prise|lever"
      - "fix|repair * hinge|cabinet|shelf|door|chair|table|furniture|drawer|handle|toy|battery|cover|plate|outlet|socket|bike|bicycle|computer|laptop"
    parts:
      screwdriver: handle

  cut:
    priority: 20
    why: "cutting with the {category}: grasp its {part} so the blade is free"
    phrases:
      - "cut"
      - "cut up|off|out|open|through|apart|down"
      - "trim"
      - "slit"
      - "sever"
      - "split"
    parts:
      knife: handle
      scissors: handles

  slice:
    priority: 20
    why: "food preparation with the {category}: grasp its {part}"
    phrases:
      - "slice"
      - "chop"
      - "dice"
      - "mince"
      - "carve"
      - "fillet"
      - "filet"
      - "julienne"
      - "debone"
      - "butter"
      - "spread"
      - "halve"
      - "quarter"
      - "portion * cake|pie|meat|roast|loaf"
      - "segment"
      - "cube"
      - "core"
      - "gut"
      - "stab|spear"
    parts:
      knife: handle

  peel:
    priority: 20
    why: "peeling with the {category}: grasp its {part}"
    phrases:
      - "peel"
      - "pare"
      - "skin"
    parts:
      knife: handle

  snip:
    priority: 20
    why: "snipping with the {category}: put the fingers through its {part}"
    phrases:
      - "snip"
      - "clip"
      - "haircut"
      - "cut out"
      - "trim * hair|fringe|bangs|beard|thread|ribbon|paper|nail|nails|fabric|string|wick|tag|label"
      - "cut * along * line"
    parts:
      scissors: handles

  drink:
    priority: 20
    why: "drinking from the {category}: grasp its {part}"
    phrases:
      - "drink"
      - "sip"
      - "gulp"
      - "swig"
      - "chug"
      - "quench"
      - "thirsty"
      - "thirst"
      - "hydrate"
      - "beverage"
      - "have a drink|sip|glass|cup|mug"
      - "take a sip|swig|gulp|drink"
      - "cup|mug|glass of"
      - "drink from|out"
      - "sip from"
    parts:
      mug: handle
      wine_glass: stem
      bottle: body

  toast:
    priority: 22
    why: "raising a toast with the {category}: hold it by the {part}"
    phrases:
      - "raise|propose|make|drink * toast"
      - "toast to"
      - "cheers"
      - "clink"
      - "swirl"
      - "sniff|smell|nose|taste * wine|champagne|bouquet"
    parts:
      wine_glass: stem

  pour:
    priority: 20
    why: "pouring from the {category}: grasp its {part} and tilt"
    phrases:
      - "pour"
      - "pour out|off|in"
      - "decant"
      - "empty"
      - "drain"
      - "water * plant|plants|flowers|garden|herbs|seedlings"
      - "serve * wine|water|juice|drink|drinks|coffee|tea"
      - "dispense * water|oil|juice"
    parts:
      bottle: body
      mug: handle
      ladle: handle
      frying_pan: handle

  fill:
    priority: 20
    why: "filling the {category}: hold it by the {part}"
    phrases:
      - "fill"
      - "refill"
      - "top up|off"
    parts:
      mug: handle
      bottle: body
      wine_glass: stem

  shake:
    priority: 20
    why: "shaking the {category}: grasp its {part}"
    phrases:
      - "shake"
      - "mix * dressing|drink|cocktail|protein|shake"
    parts:
      bottle: body
      pump_dispenser: body

  press_pump:
    priority: 20
    why: "pumping the {category}: press its {part}"
    phrases:
      - "press"
      - "push"
      - "push|press * down"
      - "pump"
      - "squirt"
      - "dispense"
      - "squeeze * out"
      - "a squirt|dollop|pump|blob|dab"
      - "get|need|use|want * soap|lotion|sanitizer|sanitiser|shampoo|cream|gel"
      - "wash|clean|sanitize|sanitise|disinfect|moisturize|moisturise * hand|hands"
      - "lather"
      - "moisturize"
      - "moisturise"
    parts:
      pump_dispenser: pump_head

  hammer:
    priority: 20
    why: "hammering: grasp the {category} by its {part} and swing the head"
    phrases:
      - "hammer"
      - "pound"
      - "nail * down|in|up|together|into|onto|to"
      - "drive * nail|nails|peg|pegs|stake|stakes|tack|tacks|spike"
      - "hit|strike|knock|bang|smash|whack|bash|thump"
      - "tap * in"
      - "tenderize|tenderise"
      - "flatten"
      - "crack * nut|nuts|walnut|walnuts|shell|shells|ice|crab|lobster"
      - "crush * ice|garlic|nuts"
      - "demolish"
      - "knock * down|in|out|off|apart"
      - "pull|take|get|yank|remove * nail|nails"
    parts:
      hammer: handle

  cook:
    priority: 20
    why: "cooking with the {category}: grasp its {part}"
    phrases:
      - "fry"
      - "cook"
      - "saute"
      - "sauté"
      - "sear"
      - "scramble"
      - "stir fry"
      - "stirfry"
      - "heat|warm * up|oil|butter|pan"
      - "reheat"
      - "griddle"
      - "toss * pancake|pancakes|crepe|crepes|vegetables|veggies|onions|pan"
      - "caramelize|caramelise"
      - "make * omelette|omelet|breakfast|eggs|pancakes|crepes|stir"
    parts:
      frying_pan: handle
      spatula: handle
    weights:
      frying_pan: 2

  flip:
    priority: 21
    why: "flipping food with the {category}: grasp its {part}"
    phrases:
      - "flip"
      - "flip over"
      - "turn * over"
      - "scrape"
      - "lift * off|out|from"
      - "slide * under"
      - "serve * lasagna|lasagne|brownie|brownies|cake|pie|cookies|burger|burgers|pancake|pancakes"
    parts:
      spatula: handle
      frying_pan: handle
    weights:
      spatula: 2

  serve_soup:
    priority: 20
    why: "serving with the {category}: grasp its {part}"
    phrases:
      - "ladle"
      - "scoop"
      - "serve"
      - "dish up|out"
      - "spoon out|up"
      - "skim"
      - "serve up"
    parts:
      ladle: handle

  stir:
    priority: 20
    why: "stirring with the {category}: grasp its {part}"
    phrases:
      - "stir"
      - "mix"
    parts:
      ladle: handle
      spatula: handle
    weights:
      ladle: 2

  illuminate:
    priority: 20
    why: "shining the {category}: grasp its {part} and point the head"
    phrases:
      - "light * up|way|path|room|area|corner|stairs"
      - "illuminate"
      - "shine"
      - "see|look|read|find|search|check * dark|darkness|under|inside|behind|night"
      - "switch|turn * on"
      - "signal"
      - "beam"
      - "point * light|beam"
      - "find * way"
      - "light"
    parts:
      flashlight: body

  clean:
    priority: 10
    why: "cleaning the {category}: hold it by the {part}"
    phrases:
      - "wash"
      - "clean"
      - "rinse"
      - "dry"
      - "wipe"
      - "scrub"
      - "polish"
      - "dust"
      - "soak"
      - "do * dishes"
      - "load|unload * dishwasher"
    parts: use_parts

  relocate:
    priority: 10
    moves: true
    why: "moving the {category}: carry it by its {part}"
    phrases:
      - "put * away|back|down|aside"
      - "put|place|set|stand|stash|leave * on|in|onto|into|inside|beside|next|near|by|under|there|here"
      - "put away"
      - "store"
      - "move"
      - "carry"
      - "tidy"
      - "clear * away|up|off|table"
      - "set * down"
      - "hang"
      - "hang up"
      - "transport"
      - "relocate"
      - "reposition"
      - "pack"
      - "unpack"
      - "shelve"
      - "bring|take|carry|move * to|into * kitchen|sink|table|counter|shelf|drawer|cupboard|cabinet|dishwasher|stove|oven|fridge|garage|workshop|bench|desk|room|office|car|garden|bathroom|bedroom|rack|box"
      - "bring|take * back|outside|inside|upstairs|downstairs|away"
    parts: carry_parts

  use:
    priority: 10
    why: "using the {category}: grasp its {part}"
    phrases:
      - "use"
      - "wield"
      - "operate"
      - "work with"
      - "utilize"
      - "utilise"
      - "make use of"
      - "sharpen"
      - "hone"
    parts: use_parts

# Things a task names that imply an object on their own: what it holds (coffee:
# a mug; soap: a pump dispenser) or what it is for (the dark: a flashlight).
# default: category -> weight; a key named after an activity replaces it when
# that activity is found ("wine" is poured from a bottle but drunk from a glass).
objects:
  # ladles
  soup|broth|stew|chili|chilli|chowder|consomme|punch|porridge|curry|gravy|stock|bisque|gumbo|minestrone|borscht|goulash|casserole|dal: {default: {ladle: 2}}
  sauce: {default: {ladle: 1, frying_pan: 1}}
  # drinks
  coffee|tea|cocoa|hot chocolate|latte|cappuccino|espresso|americano|mocha|chai|herbal tea|green tea|hot drink|cuppa|brew: {default: {mug: 2}}
  wine|champagne|prosecco|merlot|cabernet|chardonnay|sauvignon|pinot|bubbly|sherry|cava|riesling|red wine|white wine|rose wine: {default: {wine_glass: 2}, pour: {bottle: 2}, fill: {wine_glass: 2}}
  water|milk: {default: {bottle: 1, mug: 1}, pour: {bottle: 2}}
  soda|cola|coke|lemonade|juice|sparkling water|mineral water|beer|lager|ale|cider|kombucha|iced tea|smoothie|sports drink|energy drink: {default: {bottle: 2}}
  oil|olive oil|vinegar|dressing|syrup|ketchup|soy sauce|hot sauce|mustard: {default: {bottle: 2}}
  # pump dispensers
  soap|hand soap|liquid soap|lotion|hand lotion|hand cream|body lotion|moisturizer|moisturiser|shampoo|conditioner|sanitizer|sanitiser|hand sanitizer|hand sanitiser|body wash|shower gel|face wash|cleanser|dish soap|washing up liquid|sunscreen: {default: {pump_dispenser: 2}}
  # flashlights
  dark|darkness|night|nighttime|blackout|power outage|power cut|outage|basement|attic|cellar|cave|crawlspace|crawl space|tunnel|fuse box|breaker box|under the bed|under the sink|campsite|camping|night walk|shadows|pitch black|lights went out|lights are out|no light|no power: {default: {flashlight: 2}}

# Things a tool works on (an apple is cut with a knife), in the format above.
# One implies the tool only when the task does something to it with one; a
# task that grasps it ("grasp the banana"), moves it ("hand me the apple"),
# does to it what is done by hand (by_hand: activities such as peeling a
# banana) or does nothing to it is about the thing itself: an unknown object.
worked_on:
  # knives
  apple|apples|pear|peach|plum|nectarine|mango|melon|watermelon|cantaloupe|pineapple|orange|oranges|lemon|lime|grapefruit|kiwi|papaya|avocado|fruit: {default: {knife: 2}}
  banana|bananas|mandarin|mandarins|clementine|clementines|tangerine|tangerines|satsuma|satsumas|lychee|lychees: {default: {knife: 2}, by_hand: [peel]}
  bread|loaf|baguette|bagel|roll|bun|sandwich|toast|croissant|sourdough: {default: {knife: 2}}
  tomato|onion|shallot|garlic|carrot|potato|cucumber|zucchini|courgette|pepper|capsicum|celery|lettuce|cabbage|broccoli|cauliflower|leek|eggplant|aubergine|mushroom|herb|herbs|parsley|basil|ginger|vegetable|vegetables|veggie|veggies|salad|radish|beet|pumpkin|squash: {default: {knife: 2}}
  cheese|butter|ham|salami|chicken|turkey|roast|meat|beef|pork|lamb|fish|salmon|tuna|cake|pie|tart|pizza|quiche|brisket|chorizo|tofu|cucumber|brie|cheddar: {default: {knife: 2}}
  steak|sausage|sausages|bacon: {default: {knife: 1, frying_pan: 1}, cut: {knife: 2}, slice: {knife: 2}, cook: {frying_pan: 2}}
  # scissors
  paper|cardboard|card|cardstock|ribbon|string|thread|yarn|twine|fabric|cloth|felt|tape|coupon|coupons|photo|photograph|sticker|stickers|envelope|label|tag|tags|hair|fringe|bangs|sewing|craft|crafts|origami|wrapping|gift|present|newspaper|magazine|article|clipping|zip tie|cable tie|wool|plastic wrap|cling film|stitches|wick: {default: {scissors: 2}}
  package|parcel|box|bag|packaging|blister|rope: {default: {scissors: 1, knife: 1}}
  # hammers
  nail|nails|tack|tacks|thumbtack|peg|pegs|tent peg|stake|stakes|spike|plank|planks|board|boards|wall|picture hook|frame|nut|nuts|walnut|walnuts|shell|cutlet|schnitzel: {default: {hammer: 2}}
  picture|painting|poster|mirror: {default: {hammer: 1}, cut: {scissors: 2}, snip: {scissors: 2}}
  # screwdrivers
  screw|screws|bolt|bolts|hinge|hinges|battery cover|battery compartment|paint can|paint tin|lid of the paint|flat pack|flatpack|ikea|furniture|bookshelf|cabinet door|outlet cover|switch plate|wall plate|socket cover|faceplate: {default: {screwdriver: 2}}
  # frying pans / spatulas / ladles
  egg|eggs|omelette|omelet|frittata|stir fry|stirfry|fried rice|hash|mince: {default: {frying_pan: 2}, by_hand: [peel]}
  pancake|pancakes|crepe|crepes|flapjack|flapjacks: {default: {spatula: 1, frying_pan: 1}, flip: {spatula: 2}, cook: {frying_pan: 2}}
  burger|burgers|patty|patties|hash brown|hash browns|cookie|cookies|brownie|brownies|lasagna|lasagne|grilled cheese|quesadilla|fried egg|fish fillet: {default: {spatula: 2}}
  pot|stockpot|cauldron|tureen|saucepan: {default: {ladle: 1}}
  plant|plants|flowers|garden|seedlings: {default: {bottle: 1}}

# Activities that need an object the project does not have ("whisk the eggs":
# a whisk); a task about one gets a clarifying answer unless it names an object.
unsupported_activities: [whisk, "beat * egg|eggs|cream|batter", write, draw, sweep, mop, vacuum, drill, saw, "brush * teeth|hair", comb, iron, sew, knit, type, "eat * cereal|soup|yogurt|yoghurt|ice cream|rice|noodles|salad", "call|phone|text * someone|mom|mum|dad|friend", "unlock * door", "wrap * present|gift"]

# Things the project has no object for; a task about one gets a clarifying answer.
unknown_objects: [spoon, fork, chopsticks, plate, dish, tray, kettle, teapot, jar, can opener, bottle opener, corkscrew, drill, saw, wrench, spanner, pliers, chisel, axe, toothbrush, comb, brush, umbrella, key, keys, pen, pencil, marker, phone, remote, book, door, window, candle, lighter, match, matches, broom, mop, bucket, vase, cereal bowl, salad bowl, mixing bowl, ball, toy, towel, sponge, whisk, tongs, grater, peeler, rolling pin, cutting board, colander, sieve, blender, toaster, microwave, oven, fridge, laptop, mouse, cable, glasses case, sunglasses, hat, shoe, bag of chips, tape measure, stapler, ruler, iron, hairdryer]
