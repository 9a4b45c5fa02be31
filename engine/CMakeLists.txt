# One static library per folder (cmake/BuckleLibrary.cmake), in pipeline order: cli -> optimize
# -> runner -> parallel -> evaluation -> sampling -> study -> simulate -> control -> model, with
# io and numerics below everything. A folder includes and links only the folders below it
# (docs/ARCHITECTURE.md has the table).
add_subdirectory(numerics)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(simulate)
add_subdirectory(study)
add_subdirectory(sampling)
add_subdirectory(evaluation)
add_subdirectory(parallel)
add_subdirectory(runner)
add_subdirectory(optimize)
add_subdirectory(cli)
