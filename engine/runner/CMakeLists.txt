# engine/runner: a batch of samples into a results file (threads, MPI ranks, resume, Ctrl-C),
# and merging the files of shards.
buckle_library(NAME runner DEPS buckle_parallel buckle_evaluation buckle_io OpenMP::OpenMP_CXX)
