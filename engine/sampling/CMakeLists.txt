# engine/sampling: the sample plan of a sweep and the samples' random streams.
buckle_library(NAME sampling DEPS buckle_study)
