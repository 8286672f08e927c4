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
