# Pipeline order (DESIGN.md §2): model <- control <- simulate <- study <- cli; io is used by study and cli.
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(simulate)
add_subdirectory(io)
add_subdirectory(study)
add_subdirectory(cli)
