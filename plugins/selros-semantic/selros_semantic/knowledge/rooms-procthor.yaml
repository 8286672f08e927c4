# Room priors for ProcTHOR-style houses (the procedural homes of AI2-THOR), used by
# examples/procthor.yaml (backend param rooms_knowledge: procthor), laid over
# rooms.yaml: only the typical areas differ. ProcTHOR's rooms are larger than everyday ones and
# kitchens, living rooms and bedrooms have about the same size. They are the medians
# of the 73 ground-truth rooms of ../shared/data/procthor/tiny-train.jsonl.gz (the
# development set; tiny-val is held out): kitchen 18.5 m2, living room 15.9, bedroom
# 15.9, bathroom 9.4; the spread of log areas about those medians is 0.39-0.47
# (rooms.yaml's area_log_sd, 0.45, is kept).
# Regenerate the figures with benchmarks/procthor_pipeline.py --room-areas.

typical_area_m2: {Kitchen: 18.5, LivingRoom: 16, Bedroom: 16, Bathroom: 9.4}
