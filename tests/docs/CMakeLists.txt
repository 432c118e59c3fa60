# The documentation against the code (scripts/check-docs.sh): docs/tools.md against the tools' --help,
# the commands of README.md and docs/ against the tools' flags, the pictures and paths the docs name,
# the results sections the comments cite, and no diary words or experiment letters anywhere.
add_test(NAME docs_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-docs.sh ${PROJECT_BINARY_DIR})
set_tests_properties(docs_check PROPERTIES LABELS docs TIMEOUT 300)
