# The report layer. Its front-end bundle (report/dist) is built by npm in the set-up script; the
# files there are embedded into the library at build time so that a report needs no files at run
# time. Owned by the report work; see docs/report.md.
cmpcc_add_layer(cmpcc_report report nlohmann_json::nlohmann_json)
