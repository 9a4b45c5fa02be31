# engine/evaluation: one sample (or the nominal study) evaluated, and its results row.
buckle_library(NAME evaluation DEPS buckle_sampling buckle_simulate buckle_io)
