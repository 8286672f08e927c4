# Object -> room-type evidence used by the offline reasoner.
#
# Each entry gives, for the room types where the object is typically found, a
# weight on this scale (written from everyday knowledge of homes, not fitted to
# any dataset):
#   3    almost only found in that room type (toilet, bed, refrigerator)
#   2    strong sign of that room type (bath towel, pillow, kettle)
#   1    typical there, but also seen elsewhere (sink, sofa, cup)
#   0.5  weak hint
# Food is counted as kitchen evidence: in homes it is kept and prepared there.
# Types not listed get 0. Objects found everywhere (chair, painting, door parts)
# have no entry: they carry no evidence. The reasoner also discounts, per home,
# an object seen from most segments (Detic hallucinates some labels everywhere).
#
# Names are snake_case: Detic's LVIS vocabulary as printed by Detic
# (e.g. speaker_(stero_equipment), television_set) and AI2-THOR / ProcTHOR object
# types converted from CamelCase (StoveBurner -> stove_burner). `aliases` maps
# other spellings onto these entries; the lookup also drops a trailing
# "_(qualifier)" when the full name is unknown.

objects:
  # --- bathroom -----------------------------------------------------------
  toilet: {Bathroom: 3}
  cistern: {Bathroom: 3}                  # toilet tank
  toilet_tissue: {Bathroom: 3}
  toilet_paper_hanger: {Bathroom: 3}
  plunger: {Bathroom: 3}
  bathtub: {Bathroom: 3}
  bathtub_basin: {Bathroom: 3}
  shower_head: {Bathroom: 3}
  shower_curtain: {Bathroom: 3}
  shower_door: {Bathroom: 3}
  shower_glass: {Bathroom: 3}
  shower_cap: {Bathroom: 2}
  urinal: {Bathroom: 3}
  bidet: {Bathroom: 3}
  toothbrush: {Bathroom: 3}
  toothpaste: {Bathroom: 3}
  bath_towel: {Bathroom: 2}
  bath_mat: {Bathroom: 2}
  towel: {Bathroom: 1.5, Kitchen: 0.5}
  hand_towel: {Bathroom: 2, Kitchen: 0.5}
  hand_towel_holder: {Bathroom: 2, Kitchen: 0.5}
  towel_holder: {Bathroom: 2}
  towel_rack: {Bathroom: 2}
  soap: {Bathroom: 1.5, Kitchen: 0.5}
  soap_bar: {Bathroom: 2}
  soap_bottle: {Bathroom: 1.5, Kitchen: 0.5}
  soap_dish: {Bathroom: 2}
  shampoo: {Bathroom: 2}
  shaving_cream: {Bathroom: 2}
  razorblade: {Bathroom: 2}
  hair_dryer: {Bathroom: 1.5, Bedroom: 0.5}
  hair_curler: {Bathroom: 1, Bedroom: 0.5}
  hairbrush: {Bathroom: 1, Bedroom: 1}
  comb: {Bathroom: 1, Bedroom: 0.5}
  cotton_swab: {Bathroom: 2}
  lotion: {Bathroom: 1, Bedroom: 0.5}
  scrubbing_brush: {Bathroom: 1, Kitchen: 0.5}
  bathrobe: {Bathroom: 1, Bedroom: 1}
  sink: {Bathroom: 1, Kitchen: 1}
  sink_basin: {Bathroom: 1, Kitchen: 1}
  faucet: {Bathroom: 1, Kitchen: 1}
  mirror: {Bathroom: 0.5, Bedroom: 0.5}
  spray_bottle: {Bathroom: 0.5, Kitchen: 0.5}
  tissue_paper: {Bathroom: 1, Bedroom: 0.5}
  tissue_box: {Bathroom: 0.5, Bedroom: 0.5, LivingRoom: 0.5}
  laundry_hamper: {Bathroom: 1, Bedroom: 1}
  clothes_hamper: {Bathroom: 1, Bedroom: 1}
  automatic_washer: {Bathroom: 1, Kitchen: 0.5}
  clothes_dryer: {Bathroom: 1, Kitchen: 0.5}
  bucket: {Bathroom: 0.5, Kitchen: 0.5}
  pill_bottle: {Bathroom: 1}
  perfume: {Bathroom: 0.5, Bedroom: 1}
  atomizer: {Bathroom: 0.5, Bedroom: 0.5}
  # further LVIS v1 names (written from everyday knowledge, not fitted)
  aerosol_can: {Bathroom: 0.5}
  band_aid: {Bathroom: 1}
  bandage: {Bathroom: 1}
  barrette: {Bathroom: 0.5, Bedroom: 0.5}
  bobby_pin: {Bathroom: 0.5, Bedroom: 0.5}
  cleansing_agent: {Bathroom: 0.5, Kitchen: 0.5}
  clothespin: {Bathroom: 0.5}
  curling_iron: {Bathroom: 1, Bedroom: 0.5}
  dental_floss: {Bathroom: 3}
  detergent: {Bathroom: 1, Kitchen: 0.5}
  dispenser: {Bathroom: 0.5, Kitchen: 0.5}
  dixie_cup: {Bathroom: 0.5, Kitchen: 0.5}
  dropper: {Bathroom: 0.5}
  first_aid_kit: {Bathroom: 1}
  freshener: {Bathroom: 1}
  gargle: {Bathroom: 2}
  hairpin: {Bathroom: 0.5, Bedroom: 0.5}
  lip_balm: {Bathroom: 0.5, Bedroom: 0.5}
  medicine: {Bathroom: 1}
  nailfile: {Bathroom: 0.5, Bedroom: 0.5}
  scale_(measuring_instrument): {Bathroom: 1, Kitchen: 0.5}
  shaver_(electric): {Bathroom: 2}

  # --- kitchen ------------------------------------------------------------
  refrigerator: {Kitchen: 3}
  ice_maker: {Kitchen: 3}
  stove: {Kitchen: 3}
  stove_burner: {Kitchen: 3}
  stove_knob: {Kitchen: 3}
  oven: {Kitchen: 3}
  microwave_oven: {Kitchen: 3}
  toaster: {Kitchen: 3}
  toaster_oven: {Kitchen: 3}
  dishwasher: {Kitchen: 3}
  coffee_maker: {Kitchen: 3}
  range_hood: {Kitchen: 3}
  teakettle: {Kitchen: 2}
  kettle: {Kitchen: 2}
  frying_pan: {Kitchen: 3}
  pan: {Kitchen: 2}
  pot: {Kitchen: 2}
  saucepan: {Kitchen: 3}
  crock_pot: {Kitchen: 3}
  pressure_cooker: {Kitchen: 3}
  blender: {Kitchen: 2}
  mixer_(kitchen_tool): {Kitchen: 2}
  food_processor: {Kitchen: 3}
  chopping_board: {Kitchen: 3}
  cutting_board: {Kitchen: 3}
  butter_knife: {Kitchen: 2}
  knife: {Kitchen: 1.5}
  cleaver: {Kitchen: 3}
  spatula: {Kitchen: 2}
  ladle: {Kitchen: 2}
  whisk: {Kitchen: 2}
  wooden_spoon: {Kitchen: 2}
  tongs: {Kitchen: 2}
  can_opener: {Kitchen: 3}
  corkscrew: {Kitchen: 1}
  spoon: {Kitchen: 1}
  fork: {Kitchen: 1}
  plate: {Kitchen: 1, LivingRoom: 0.5}
  dish: {Kitchen: 1}
  bowl: {Kitchen: 1.5}
  cup: {Kitchen: 1}
  mug: {Kitchen: 1}
  wineglass: {Kitchen: 0.5, LivingRoom: 0.5}
  wine_bottle: {Kitchen: 1}
  wine_bucket: {Kitchen: 1, LivingRoom: 0.5}
  water_jug: {Kitchen: 1}
  pitcher_(vessel_for_liquid): {Kitchen: 1}
  teapot: {Kitchen: 1.5}
  coffeepot: {Kitchen: 2}
  canister: {Kitchen: 1}
  jar: {Kitchen: 1}
  salt_shaker: {Kitchen: 2}
  pepper_shaker: {Kitchen: 2}
  spice_rack: {Kitchen: 3}
  dishrag: {Kitchen: 2}
  dishtowel: {Kitchen: 2}
  dish_sponge: {Kitchen: 2}
  sponge: {Kitchen: 1, Bathroom: 0.5}
  paper_towel: {Kitchen: 2}
  paper_towel_roll: {Kitchen: 2}
  aluminum_foil: {Kitchen: 2}
  counter_top: {Kitchen: 1.5}
  place_mat: {Kitchen: 1, LivingRoom: 0.5}
  tablecloth: {Kitchen: 0.5, LivingRoom: 0.5}
  napkin: {Kitchen: 1}
  tray: {Kitchen: 0.5}
  dining_table: {Kitchen: 1, LivingRoom: 1}
  high_chair: {Kitchen: 1}
  apple: {Kitchen: 2}
  banana: {Kitchen: 2}
  bread: {Kitchen: 2}
  egg: {Kitchen: 2}
  lettuce: {Kitchen: 2}
  tomato: {Kitchen: 2}
  potato: {Kitchen: 2}
  onion: {Kitchen: 2}
  carrot: {Kitchen: 2}
  cabbage: {Kitchen: 2}
  lemon: {Kitchen: 2}
  orange_(fruit): {Kitchen: 2}
  melon: {Kitchen: 2}
  watermelon: {Kitchen: 2}
  pizza: {Kitchen: 2}
  cake: {Kitchen: 2}
  cookie: {Kitchen: 1}
  doughnut: {Kitchen: 1}
  sandwich: {Kitchen: 2}
  milk: {Kitchen: 2}
  pumpkin: {Kitchen: 1}
  gourd: {Kitchen: 1}
  # further LVIS v1 names (written from everyday knowledge, not fitted)
  alcohol: {Kitchen: 1, LivingRoom: 0.5}
  almond: {Kitchen: 1}
  applesauce: {Kitchen: 2}
  apricot: {Kitchen: 2}
  apron: {Kitchen: 2}
  artichoke: {Kitchen: 2}
  asparagus: {Kitchen: 2}
  avocado: {Kitchen: 2}
  bagel: {Kitchen: 2}
  baguet: {Kitchen: 2}
  batter_(food): {Kitchen: 2}
  bean_curd: {Kitchen: 2}
  beef_(food): {Kitchen: 2}
  beer_bottle: {Kitchen: 1, LivingRoom: 0.5}
  beer_can: {Kitchen: 1, LivingRoom: 0.5}
  bell_pepper: {Kitchen: 2}
  bib: {Kitchen: 1}
  blackberry: {Kitchen: 2}
  blueberry: {Kitchen: 2}
  bottle: {Kitchen: 0.5}
  bottle_cap: {Kitchen: 0.5}
  bottle_opener: {Kitchen: 2}
  bread_bin: {Kitchen: 3}
  broccoli: {Kitchen: 2}
  broom: {Kitchen: 0.5}
  brownie: {Kitchen: 1}
  brussels_sprouts: {Kitchen: 2}
  bun: {Kitchen: 2}
  burrito: {Kitchen: 1.5}
  butter: {Kitchen: 2}
  cabinet: {Kitchen: 0.5}
  can: {Kitchen: 1}
  candy_bar: {Kitchen: 1}
  cantaloup: {Kitchen: 2}
  cappuccino: {Kitchen: 1}
  carton: {Kitchen: 1}
  casserole: {Kitchen: 2}
  cauliflower: {Kitchen: 2}
  cayenne_(spice): {Kitchen: 2}
  celery: {Kitchen: 2}
  cherry: {Kitchen: 2}
  chickpea: {Kitchen: 2}
  chili_(vegetable): {Kitchen: 2}
  chinaware: {Kitchen: 1}
  chocolate_bar: {Kitchen: 1}
  chocolate_milk: {Kitchen: 1}
  chocolate_mousse: {Kitchen: 1}
  chopstick: {Kitchen: 2}
  cider: {Kitchen: 1}
  clementine: {Kitchen: 2}
  cocoa_(beverage): {Kitchen: 1}
  coconut: {Kitchen: 2}
  colander: {Kitchen: 3}
  coleslaw: {Kitchen: 1.5}
  condiment: {Kitchen: 2}
  cooking_utensil: {Kitchen: 3}
  cork_(bottle_plug): {Kitchen: 1}
  cornbread: {Kitchen: 2}
  cornmeal: {Kitchen: 2}
  crabmeat: {Kitchen: 2}
  cracker: {Kitchen: 1}
  crape: {Kitchen: 1.5}
  cream_pitcher: {Kitchen: 1}
  crescent_roll: {Kitchen: 1.5}
  crisp_(potato_chip): {Kitchen: 1}
  crouton: {Kitchen: 2}
  cucumber: {Kitchen: 2}
  cupboard: {Kitchen: 1}
  cupcake: {Kitchen: 1}
  date_(fruit): {Kitchen: 2}
  dishwasher_detergent: {Kitchen: 3}
  dustpan: {Kitchen: 0.5}
  eclair: {Kitchen: 1}
  edible_corn: {Kitchen: 2}
  egg_roll: {Kitchen: 1.5}
  egg_yolk: {Kitchen: 2}
  eggbeater: {Kitchen: 3}
  eggplant: {Kitchen: 2}
  escargot: {Kitchen: 1.5}
  fig_(fruit): {Kitchen: 2}
  fire_extinguisher: {Kitchen: 0.5}
  fish_(food): {Kitchen: 2}
  flute_glass: {Kitchen: 0.5, LivingRoom: 0.5}
  french_toast: {Kitchen: 1.5}
  fruit_juice: {Kitchen: 1.5}
  fudge: {Kitchen: 1}
  funnel: {Kitchen: 2}
  garbage: {Kitchen: 0.5}
  garlic: {Kitchen: 2}
  gelatin: {Kitchen: 1.5}
  ginger: {Kitchen: 2}
  glass_(drink_container): {Kitchen: 1}
  grape: {Kitchen: 2}
  grater: {Kitchen: 3}
  gravy_boat: {Kitchen: 2}
  green_bean: {Kitchen: 2}
  green_onion: {Kitchen: 2}
  griddle: {Kitchen: 3}
  grits: {Kitchen: 2}
  grocery_bag: {Kitchen: 1}
  ham: {Kitchen: 2}
  hamburger: {Kitchen: 1.5}
  honey: {Kitchen: 2}
  hot_sauce: {Kitchen: 2}
  hotplate: {Kitchen: 3}
  hummus: {Kitchen: 2}
  ice_pack: {Kitchen: 0.5}
  icecream: {Kitchen: 1}
  igniter: {Kitchen: 0.5, LivingRoom: 0.5}
  jam: {Kitchen: 2}
  jelly_bean: {Kitchen: 1}
  kitchen_table: {Kitchen: 2}
  kiwi_fruit: {Kitchen: 2}
  lamb_chop: {Kitchen: 2}
  lasagna: {Kitchen: 1.5}
  legume: {Kitchen: 2}
  lemonade: {Kitchen: 1}
  lime: {Kitchen: 2}
  liquor: {Kitchen: 1, LivingRoom: 0.5}
  lollipop: {Kitchen: 1}
  magnet: {Kitchen: 1}
  mandarin_orange: {Kitchen: 2}
  martini: {Kitchen: 0.5, LivingRoom: 0.5}
  mashed_potato: {Kitchen: 1.5}
  masher: {Kitchen: 3}
  matchbox: {Kitchen: 0.5, LivingRoom: 0.5}
  measuring_cup: {Kitchen: 3}
  meatball: {Kitchen: 1.5}
  milkshake: {Kitchen: 1}
  mint_candy: {Kitchen: 1}
  mop: {Kitchen: 0.5, Bathroom: 0.5}
  muffin: {Kitchen: 1}
  mushroom: {Kitchen: 2}
  nutcracker: {Kitchen: 1}
  octopus_(food): {Kitchen: 2}
  olive_oil: {Kitchen: 2}
  omelet: {Kitchen: 1.5}
  pancake: {Kitchen: 1.5}
  papaya: {Kitchen: 2}
  paper_plate: {Kitchen: 1}
  pastry: {Kitchen: 1}
  patty_(food): {Kitchen: 2}
  pea_(food): {Kitchen: 2}
  peach: {Kitchen: 2}
  peanut_butter: {Kitchen: 2}
  pear: {Kitchen: 2}
  peeler_(tool_for_fruit_and_vegetables): {Kitchen: 3}
  pepper: {Kitchen: 2}
  persimmon: {Kitchen: 2}
  pickle: {Kitchen: 2}
  pie: {Kitchen: 2}
  pineapple: {Kitchen: 2}
  pita_(bread): {Kitchen: 2}
  plastic_bag: {Kitchen: 0.5}
  platter: {Kitchen: 1}
  pop_(soda): {Kitchen: 1}
  popsicle: {Kitchen: 1}
  potholder: {Kitchen: 3}
  prawn: {Kitchen: 2}
  pretzel: {Kitchen: 1}
  prune: {Kitchen: 2}
  pudding: {Kitchen: 1}
  quesadilla: {Kitchen: 1.5}
  quiche: {Kitchen: 1.5}
  radish: {Kitchen: 2}
  raspberry: {Kitchen: 2}
  reamer_(juicer): {Kitchen: 3}
  rib_(food): {Kitchen: 2}
  rolling_pin: {Kitchen: 3}
  root_beer: {Kitchen: 1}
  salad: {Kitchen: 1.5}
  salami: {Kitchen: 2}
  salmon_(food): {Kitchen: 2}
  salsa: {Kitchen: 2}
  saucer: {Kitchen: 1}
  sausage: {Kitchen: 2}
  shaker: {Kitchen: 1}
  sherbert: {Kitchen: 1}
  shopping_bag: {Kitchen: 0.5}
  shot_glass: {Kitchen: 0.5, LivingRoom: 0.5}
  skewer: {Kitchen: 2}
  smoothie: {Kitchen: 1}
  soup: {Kitchen: 1.5}
  sour_cream: {Kitchen: 2}
  squid_(food): {Kitchen: 2}
  steak_(food): {Kitchen: 2}
  steak_knife: {Kitchen: 2}
  step_stool: {Kitchen: 0.5}
  stew: {Kitchen: 1.5}
  stirrer: {Kitchen: 1}
  stool: {Kitchen: 0.5}
  strainer: {Kitchen: 3}
  straw_(for_drinking): {Kitchen: 1}
  strawberry: {Kitchen: 2}
  string_cheese: {Kitchen: 2}
  sugar_bowl: {Kitchen: 2}
  sushi: {Kitchen: 1.5}
  sweet_potato: {Kitchen: 2}
  taco: {Kitchen: 1.5}
  tea_bag: {Kitchen: 2}
  thermos_bottle: {Kitchen: 1}
  timer: {Kitchen: 1}
  toast_(food): {Kitchen: 2}
  toothpick: {Kitchen: 1}
  tortilla: {Kitchen: 2}
  trash_can: {Kitchen: 0.5}
  truffle_(chocolate): {Kitchen: 1}
  turkey_(food): {Kitchen: 2}
  turnip: {Kitchen: 2}
  vinegar: {Kitchen: 2}
  waffle: {Kitchen: 1.5}
  waffle_iron: {Kitchen: 3}
  water_cooler: {Kitchen: 0.5}
  whipped_cream: {Kitchen: 2}
  wok: {Kitchen: 3}
  yogurt: {Kitchen: 2}
  zucchini: {Kitchen: 2}

  # --- living room --------------------------------------------------------
  sofa: {LivingRoom: 2}
  armchair: {LivingRoom: 1.5}
  sofa_bed: {LivingRoom: 1, Bedroom: 1}
  coffee_table: {LivingRoom: 2}
  television_set: {LivingRoom: 1.5, Bedroom: 0.5}
  tv_stand: {LivingRoom: 1.5, Bedroom: 0.5}
  remote_control: {LivingRoom: 1.5, Bedroom: 0.5}
  speaker_(stero_equipment): {LivingRoom: 1}
  stereo_(sound_system): {LivingRoom: 1}
  videotape: {LivingRoom: 1}
  joystick: {LivingRoom: 1}
  fireplace: {LivingRoom: 2}
  piano: {LivingRoom: 2}
  ottoman: {LivingRoom: 1, Bedroom: 0.5}
  footstool: {LivingRoom: 1}
  beanbag: {LivingRoom: 1, Bedroom: 0.5}
  cushion: {LivingRoom: 1, Bedroom: 0.5}
  bookcase: {LivingRoom: 1, Bedroom: 0.5}
  magazine: {LivingRoom: 1}
  newspaper: {LivingRoom: 1}
  houseplant: {LivingRoom: 0.5}
  flowerpot: {LivingRoom: 0.5}
  flower_arrangement: {LivingRoom: 0.5}
  vase: {LivingRoom: 0.5}
  statue_(sculpture): {LivingRoom: 0.5}
  aquarium: {LivingRoom: 1}
  fishbowl: {LivingRoom: 0.5}
  floor_lamp: {LivingRoom: 0.5, Bedroom: 0.5}
  side_table: {LivingRoom: 0.5, Bedroom: 0.5}
  shelving_unit: {LivingRoom: 0.5}
  shelf: {LivingRoom: 0.5, Kitchen: 0.5}
  rug: {LivingRoom: 0.5}
  candle_holder: {LivingRoom: 0.5}
  clock: {LivingRoom: 0.5, Kitchen: 0.5}
  dog_bed: {LivingRoom: 1}
  bench: {LivingRoom: 0.5}
  # further LVIS v1 names (written from everyday knowledge, not fitted)
  amplifier: {LivingRoom: 1}
  ashtray: {LivingRoom: 1}
  award: {LivingRoom: 0.5, Bedroom: 0.5}
  banjo: {LivingRoom: 0.5}
  birdcage: {LivingRoom: 0.5}
  book: {LivingRoom: 0.5, Bedroom: 0.5}
  candle: {LivingRoom: 0.5}
  carnation: {LivingRoom: 0.5}
  cassette: {LivingRoom: 0.5}
  cd_player: {LivingRoom: 1}
  chaise_longue: {LivingRoom: 1, Bedroom: 0.5}
  chandelier: {LivingRoom: 0.5}
  checkerboard: {LivingRoom: 0.5}
  chessboard: {LivingRoom: 0.5}
  christmas_tree: {LivingRoom: 2}
  cigar_box: {LivingRoom: 0.5}
  coaster: {LivingRoom: 1}
  drum_(musical_instrument): {LivingRoom: 0.5}
  figurine: {LivingRoom: 0.5}
  gameboard: {LivingRoom: 0.5}
  guitar: {LivingRoom: 0.5, Bedroom: 0.5}
  harmonium: {LivingRoom: 1}
  hookah: {LivingRoom: 0.5}
  knitting_needle: {LivingRoom: 0.5}
  log: {LivingRoom: 0.5}
  music_stool: {LivingRoom: 1}
  musical_instrument: {LivingRoom: 0.5}
  oil_lamp: {LivingRoom: 0.5}
  phonograph_record: {LivingRoom: 0.5}
  playpen: {LivingRoom: 1, Bedroom: 0.5}
  poker_(fire_stirring_tool): {LivingRoom: 2}
  pool_table: {LivingRoom: 1}
  pottery: {LivingRoom: 0.5}
  projector: {LivingRoom: 1}
  radio_receiver: {LivingRoom: 0.5, Kitchen: 0.5}
  recliner: {LivingRoom: 1.5}
  record_player: {LivingRoom: 1}
  rocking_chair: {LivingRoom: 1, Bedroom: 0.5}
  subwoofer: {LivingRoom: 1}
  tinsel: {LivingRoom: 0.5}
  tobacco_pipe: {LivingRoom: 0.5}
  violin: {LivingRoom: 0.5}

  # --- bedroom ------------------------------------------------------------
  bed: {Bedroom: 3}
  bunk_bed: {Bedroom: 3}
  mattress: {Bedroom: 3}
  headboard: {Bedroom: 3}
  bedspread: {Bedroom: 3}
  quilt: {Bedroom: 3}
  crib: {Bedroom: 3}
  pillow: {Bedroom: 2, LivingRoom: 0.5}
  blanket: {Bedroom: 2, LivingRoom: 0.5}
  teddy_bear: {Bedroom: 2}
  doll: {Bedroom: 1}
  toy: {Bedroom: 0.5, LivingRoom: 0.5}
  alarm_clock: {Bedroom: 2}
  dresser: {Bedroom: 2}
  armoire: {Bedroom: 2}
  wardrobe: {Bedroom: 2}
  clothes_hanger: {Bedroom: 1}
  coatrack: {Bedroom: 0.5, LivingRoom: 0.5}
  desk: {Bedroom: 1, LivingRoom: 0.5}
  desk_lamp: {Bedroom: 1}
  lamp: {Bedroom: 0.5, LivingRoom: 0.5}
  lampshade: {Bedroom: 0.5, LivingRoom: 0.5}
  laptop_computer: {Bedroom: 0.5, LivingRoom: 0.5}
  desktop_computer: {Bedroom: 1, LivingRoom: 0.5}
  computer_keyboard: {Bedroom: 1, LivingRoom: 0.5}
  monitor_(computer_equipment): {Bedroom: 0.5, LivingRoom: 0.5}
  mouse_(computer_equipment): {Bedroom: 0.5, LivingRoom: 0.5}
  poster: {Bedroom: 0.5}
  curtain: {Bedroom: 0.5, LivingRoom: 0.5}
  slipper_(footwear): {Bedroom: 1}
  shoe: {Bedroom: 0.5}
  boot: {Bedroom: 0.5}
  necklace: {Bedroom: 1}
  watch: {Bedroom: 0.5}
  handbag: {Bedroom: 0.5}
  suitcase: {Bedroom: 1}
  backpack: {Bedroom: 0.5}
  ironing_board: {Bedroom: 1}
  safe: {Bedroom: 1}
  dumbbell: {Bedroom: 0.5, LivingRoom: 0.5}
  baseball_bat: {Bedroom: 0.5}
  tennis_racket: {Bedroom: 0.5}
  basketball: {Bedroom: 0.5}
  cellular_telephone: {Bedroom: 0.5}
  file_cabinet: {Bedroom: 0.5}
  drawer: {Bedroom: 0.5}
  # further LVIS v1 names (written from everyday knowledge, not fitted)
  anklet: {Bedroom: 0.5}
  ballet_skirt: {Bedroom: 0.5}
  barbell: {Bedroom: 0.5, LivingRoom: 0.5}
  baseball: {Bedroom: 0.5}
  baseball_glove: {Bedroom: 0.5}
  bedpan: {Bedroom: 1}
  binder: {Bedroom: 0.5}
  bracelet: {Bedroom: 0.5}
  brassiere: {Bedroom: 1}
  broach: {Bedroom: 0.5}
  choker: {Bedroom: 0.5}
  comic_book: {Bedroom: 0.5}
  corset: {Bedroom: 0.5}
  cufflink: {Bedroom: 0.5}
  diaper: {Bedroom: 1, Bathroom: 0.5}
  diary: {Bedroom: 1}
  dollhouse: {Bedroom: 1}
  duffel_bag: {Bedroom: 0.5}
  earphone: {Bedroom: 0.5}
  earplug: {Bedroom: 1}
  earring: {Bedroom: 0.5}
  flip_flop_(sandal): {Bedroom: 0.5}
  football_(american): {Bedroom: 0.5}
  futon: {Bedroom: 1, LivingRoom: 1}
  globe: {Bedroom: 0.5}
  hatbox: {Bedroom: 1}
  headset: {Bedroom: 0.5}
  hockey_stick: {Bedroom: 0.5}
  iron_(for_clothing): {Bedroom: 1}
  jewel: {Bedroom: 0.5}
  jewelry: {Bedroom: 1}
  lego: {Bedroom: 1, LivingRoom: 0.5}
  mat_(gym_equipment): {Bedroom: 0.5, LivingRoom: 0.5}
  mousepad: {Bedroom: 0.5, LivingRoom: 0.5}
  nightshirt: {Bedroom: 1}
  notebook: {Bedroom: 0.5}
  pacifier: {Bedroom: 1}
  pajamas: {Bedroom: 1}
  pantyhose: {Bedroom: 0.5}
  pencil_box: {Bedroom: 0.5}
  pencil_sharpener: {Bedroom: 0.5}
  piggy_bank: {Bedroom: 1}
  printer: {Bedroom: 0.5}
  puppet: {Bedroom: 0.5}
  racket: {Bedroom: 0.5}
  ring: {Bedroom: 0.5}
  robe: {Bedroom: 0.5, Bathroom: 0.5}
  sewing_machine: {Bedroom: 0.5}
  sleeping_bag: {Bedroom: 0.5}
  soccer_ball: {Bedroom: 0.5}
  sock: {Bedroom: 0.5}
  softball: {Bedroom: 0.5}
  tennis_ball: {Bedroom: 0.5}
  tights_(clothing): {Bedroom: 0.5}
  trunk: {Bedroom: 0.5}
  underdrawers: {Bedroom: 1}
  underwear: {Bedroom: 1}
  volleyball: {Bedroom: 0.5}
  webcam: {Bedroom: 0.5}

aliases:
  # AI2-THOR / ProcTHOR types whose snake_case spelling differs from the entries
  fridge: refrigerator
  microwave: microwave_oven
  coffee_machine: coffee_maker
  television: television_set
  tv: television_set
  laptop: laptop_computer
  cell_phone: cellular_telephone
  desktop: desktop_computer
  toilet_paper: toilet_tissue
  arm_chair: armchair
  house_plant: houseplant
  teddy: teddy_bear
  counter: counter_top
  countertop: counter_top
  statue: statue_(sculpture)
  scrub_brush: scrubbing_brush
  soap_dispenser: soap_bottle
  pepper_mill: pepper_shaker
  wine_glass: wineglass
  pitcher: pitcher_(vessel_for_liquid)
  # everyday spellings
  couch: sofa
  settee: sofa
  loveseat: sofa
  fridge_freezer: refrigerator
  nightstand: side_table
  bedside_table: side_table
  night_stand: side_table
  chest_of_drawers: dresser
  bath_tub: bathtub
  shower: shower_head
  wash_basin: sink
  washing_machine: automatic_washer
  cooker: stove
  kitchen_sink: sink
  speaker: speaker_(stero_equipment)
  tv_set: television_set
  # further LVIS v1 names (second names of the entries above)
  arctic_(type_of_shoe): shoe
  bible: book
  birthday_cake: cake
  boiled_egg: egg
  chocolate_cake: cake
  clutch_bag: handbag
  coat_hanger: clothes_hanger
  trophy_cup: award
  hamper: laundry_hamper
  hand_glass: mirror
  hardback_book: book
  highchair: high_chair
  fume_hood: range_hood
  monitor_(computer_equipment)_computer_monitor: monitor_(computer_equipment)
  orange_juice: fruit_juice
  paperback_book: book
  rag_doll: doll
  salad_plate: plate
  saltshaker: salt_shaker
  sandal_(type_of_shoe): shoe
  sculpture: statue_(sculpture)
  shoulder_bag: handbag
  soup_bowl: bowl
  soupspoon: spoon
  soya_milk: milk
  tabasco_sauce: hot_sauce
  table_lamp: lamp
  teacup: cup
  tequila: liquor
  tinfoil: aluminum_foil
  vodka: liquor
  wall_clock: clock
  washbasin: sink
  water_faucet: faucet
  wedding_cake: cake
  wedding_ring: ring
  bouquet: flower_arrangement
