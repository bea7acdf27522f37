#include "bsgen/output/generate_files.hpp"

#include "bsgen/output/grid_output.hpp"

namespace bsgen::output {

MeasuredGrid generate_measured_grid(const io::LoadedMesh& mesh, const Options& options, Progress* progress) {
  MeasuredGrid m;
  m.grid = generate_grid(mesh.metric, options, progress,
                         {mesh.fort15 ? &*mesh.fort15 : nullptr, mesh.fort17 ? &*mesh.fort17 : nullptr});
  const GeneratedGrid& g = m.grid;
  // The measures of report.json and the summary, the coastline fidelity and the topology audit against the input
  // included, before the files: each uses every thread (beside the writers the audit ran on one core and was the
  // longest job by far).
  m.report = measure_grid(g, mesh.metric);
  m.report.topology = measure_grid_topology(g);
  m.report_json = report_json(m.report, g);
  m.report_json["fidelity"]["topology"] = topology_json(m.report.topology, g);
  m.report_json["unrepresentable"] = unrepresentable_json(m.report.topology, g);
  m.report_json["timings_s"]["topology_audit"] = m.report.topology.seconds;
  m.report_json["input"]["file"] = mesh.path;
  return m;
}

std::vector<std::string> write_measured_grid(const io::LoadedMesh& mesh, const MeasuredGrid& m,
                                             const std::filesystem::path& dir, OutputContext context,
                                             std::vector<std::string>* notes) {
  context.name = std::filesystem::path(mesh.path).stem().string();
  context.input_crs = mesh.input.crs;
  context.fort15 = mesh.fort15 ? &*mesh.fort15 : nullptr;
  context.fort17 = mesh.fort17 ? &*mesh.fort17 : nullptr;
  context.input = &mesh.metric;
  context.notes = notes;
  return write_generated_grid(dir, m.grid, m.report, m.report_json, context);
}

GridFilesResult generate_grid_files(const io::LoadedMesh& mesh, const Options& options,
                                    const std::filesystem::path& dir, OutputContext context, Progress* progress) {
  MeasuredGrid m = generate_measured_grid(mesh, options, progress);
  GridFilesResult res;
  res.files = write_measured_grid(mesh, m, dir, std::move(context), &res.notes);
  res.grid = std::move(m.grid);
  res.report = std::move(m.report);
  return res;
}

} // namespace bsgen::output
