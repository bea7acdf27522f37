#include "bsgen/output/generate_files.hpp"

#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

GridFilesResult generate_grid_files(const io::LoadedMesh& mesh, const Options& options,
                                    const std::filesystem::path& dir, OutputContext context, Progress* progress) {
  GridFilesResult res;
  res.grid = generate_grid(mesh.metric, options, progress,
                           {mesh.fort15 ? &*mesh.fort15 : nullptr, mesh.fort17 ? &*mesh.fort17 : nullptr});
  const GeneratedGrid& g = res.grid;
  // The measures of report.json and the summary, the coastline fidelity and the topology audit against the input
  // included, before the files: each uses every thread (beside the writers the audit ran on one core and was the
  // longest job by far).
  res.report = measure_grid(g, mesh.metric);
  res.report.topology = measure_grid_topology(g);
  nlohmann::json report = report_json(res.report, g);
  report["fidelity"]["topology"] = topology_json(res.report.topology, g);
  report["unrepresentable"] = unrepresentable_json(res.report.topology, g);
  report["timings_s"]["topology_audit"] = res.report.topology.seconds;
  report["input"]["file"] = mesh.path;
  context.name = std::filesystem::path(mesh.path).stem().string();
  context.input_crs = mesh.input.crs;
  context.fort15 = mesh.fort15 ? &*mesh.fort15 : nullptr;
  context.fort17 = mesh.fort17 ? &*mesh.fort17 : nullptr;
  context.input = &mesh.metric;
  context.notes = &res.notes;
  res.files = write_generated_grid(dir, g, res.report, report, context);
  return res;
}

} // namespace bsgen::output
