metapg_library(metapg_graph
  SOURCES value_type.cc op.cc graph.cc canonical.cc graph_file.cc equation_printer.cc
          dot_printer.cc random_node.cc warm_start.cc discrete_warm_start.cc
          on_policy_warm_start.cc graph_inputs.cc offered_inputs.cc blend.cc
  DEPS metapg_core nlohmann_json::nlohmann_json)
metapg_test(metapg_graph_test TIMEOUT 120
  SOURCES op_test.cc graph_test.cc canonical_test.cc graph_file_test.cc equation_printer_test.cc
          random_node_test.cc warm_start_test.cc discrete_warm_start_test.cc offered_inputs_test.cc
          on_policy_warm_start_test.cc blend_test.cc
  DEPS metapg_graph)
