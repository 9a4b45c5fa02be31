# Pipeline order (docs/ARCHITECTURE.md#the-pipeline): model <- control <- simulate <- study <- cli;
# io and parallel (MPI session, message encoding) are used by study and cli.
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(simulate)
add_subdirectory(io)
add_subdirectory(parallel)
add_subdirectory(study)
add_subdirectory(cli)
