// The Python module's native part (_coopmmr): scenarios, the offline plan
// and the closed-loop run, with numpy arrays out. python/coopmmr/__init__.py
// wraps it into the public API.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "coopmmr/io/run_outputs.hpp"
#include "coopmmr/scenario/import_map.hpp"
#include "coopmmr/scenario/load.hpp"
#include "coopmmr/sim/pipeline.hpp"

namespace py = pybind11;
using namespace coopmmr;

namespace {

Eigen::MatrixXd Rows(const geometry::VertexList& points) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return m;
}

struct PyRegion {
  int segment = 0;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::MatrixXd vertices;
};

PyRegion RegionOf(const global::ConvexRegion& r) {
  PyRegion out;
  out.segment = r.segment;
  out.A = r.polygon.A();
  out.b = r.polygon.b();
  out.vertices = Rows(r.polygon.vertices());
  return out;
}

// A planned scenario kept whole, so run() uses exactly the plan returned.
struct PyPlan {
  sim::PlannedScenario planned;
};

struct PyRun {
  Eigen::MatrixXd trajectory;
  std::vector<std::string> columns;
  std::string summary_json;
  bool reached = false;
  std::string reason;
};

}  // namespace

PYBIND11_MODULE(_coopmmr, m) {
  m.doc() = "coopmmr native module; use the coopmmr package.";
  static py::exception<scenario::ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::ScenarioError& e) {
      // The CLI's message, without its program-name prefix.
      scenario_error(("invalid scenario: " + std::string(e.what())).c_str());
    }
  });

  py::class_<scenario::Scenario>(m, "Scenario")
      .def_static("from_file", &scenario::LoadScenario, py::arg("path"), "Loads and validates a scenario YAML file.")
      .def_static("from_text", &scenario::ParseScenario, py::arg("text"), py::arg("source") = "<text>",
                  "Parses scenario YAML (or JSON) text; `source` names it in messages.")
      .def_property_readonly("name", [](const scenario::Scenario& s) { return s.name; })
      .def_property_readonly("source", [](const scenario::Scenario& s) { return s.source; })
      .def_property_readonly("num_robots", [](const scenario::Scenario& s) { return s.robots.size(); })
      .def("__repr__", [](const scenario::Scenario& s) {
        return "<coopmmr.Scenario '" + s.name + "', " + std::to_string(s.robots.size()) + " robots>";
      });

  py::class_<PyRegion>(m, "Region")
      .def_readonly("segment", &PyRegion::segment)
      .def_readonly("A", &PyRegion::A)
      .def_readonly("b", &PyRegion::b)
      .def_readonly("vertices", &PyRegion::vertices);

  py::class_<PyPlan>(m, "Plan")
      .def_property_readonly("ok", [](const PyPlan& p) { return p.planned.plan.ok(); })
      .def_property_readonly("status", [](const PyPlan& p) { return std::string(global::ToString(p.planned.plan.status)); })
      .def_property_readonly("reason", [](const PyPlan& p) { return p.planned.plan.reason; })
      .def_property_readonly("path", [](const PyPlan& p) { return Rows(p.planned.plan.path); })
      .def_property_readonly("path_length", [](const PyPlan& p) { return p.planned.plan.path_length; })
      .def_property_readonly("regions",
                             [](const PyPlan& p) {
                               std::vector<PyRegion> out;
                               for (const auto& r : p.planned.plan.regions) out.push_back(RegionOf(r));
                               return out;
                             })
      .def_property_readonly("reference_control_points",
                             [](const PyPlan& p) { return Rows(p.planned.plan.reference.control_points); })
      .def_property_readonly("reference_samples", [](const PyPlan& p) { return Rows(p.planned.plan.reference.samples); })
      .def_property_readonly("reference_duration", [](const PyPlan& p) { return p.planned.plan.reference.duration(); })
      .def_property_readonly("dilation_radius", [](const PyPlan& p) { return p.planned.plan.dilation_radius; })
      .def_property_readonly("formation_radius", [](const PyPlan& p) { return p.planned.formation_radius; })
      .def_property_readonly("timing", [](const PyPlan& p) {
        const auto& t = p.planned.plan.timing;
        return std::map<std::string, double>{{"path", t.path}, {"regions", t.regions}, {"reference", t.reference}};
      });

  m.def(
      "import_map",
      [](const std::string& map_yaml, const std::string& template_text, const std::string& template_source,
         const Eigen::Vector2d& start, const Eigen::Vector2d& goal, bool unknown_free, double tolerance,
         const std::string& output_path) {
        scenario::ImportMapOptions o;
        o.start = start;
        o.goal = goal;
        o.unknown_is_free = unknown_free;
        o.tolerance = tolerance;
        o.output_path = output_path;
        const auto imported = scenario::ImportMap(scenario::LoadOccupancyMap(map_yaml), template_text, template_source, o);
        const auto& st = imported.stats;
        const std::map<std::string, double> stats{
            {"cols", st.cols}, {"rows", st.rows}, {"free_cells", st.free_cells}, {"occupied_cells", st.occupied_cells},
            {"unknown_cells", st.unknown_cells}, {"blocked_cells", st.blocked_cells}, {"polygons", st.polygons},
            {"vertices", st.vertices}, {"free_area_lost", st.free_area_lost}, {"free_cells_lost", st.free_cells_lost}, {"seconds", st.seconds}};
        return py::make_tuple(imported.scenario, imported.yaml, stats);
      },
      py::arg("map_yaml"), py::arg("template_text"), py::arg("template_source"), py::arg("start"), py::arg("goal"),
      py::arg("unknown_free"), py::arg("tolerance"), py::arg("output_path"),
      "A scenario from a ROS map_server map: (Scenario, YAML text, statistics).");

  m.def(
      "plan", [](const scenario::Scenario& s) { return PyPlan{sim::PlanScenario(s)}; }, py::arg("scenario"),
      "The offline stage: formation radius, dilated obstacles, shortest path, convex regions, reference.");

  py::class_<PyRun>(m, "RawRun")
      .def_readonly("trajectory", &PyRun::trajectory)
      .def_readonly("columns", &PyRun::columns)
      .def_readonly("summary_json", &PyRun::summary_json)
      .def_readonly("reached", &PyRun::reached)
      .def_readonly("reason", &PyRun::reason);

  m.def(
      "run",
      [](const scenario::Scenario& s, const PyPlan& plan, const std::function<void(int, double, double, std::string)>& progress,
         double solve_time_cap) {
        sim::RunScenarioOptions options;
        options.solve_time_cap = solve_time_cap;
        if (progress)
          options.on_horizon = [&](const sim::HorizonRecord& h, double t, int k) {
            py::gil_scoped_acquire gil;
            progress(k, t, h.solve_time, h.status());
          };
        sim::RunResult run;
        {
          py::gil_scoped_release release;
          run = sim::RunScenario(s, plan.planned, options);
        }
        const io::MeasuredRun measured = io::MeasureRun(s, run, plan.planned.plan.ok() ? plan.planned.plan.path_length : 0.0);
        PyRun out;
        out.columns = measured.table.header;
        out.trajectory.resize(static_cast<Eigen::Index>(measured.table.rows.size()),
                              static_cast<Eigen::Index>(out.columns.size()));
        for (std::size_t r = 0; r < measured.table.rows.size(); ++r)
          for (std::size_t c = 0; c < out.columns.size(); ++c)
            out.trajectory(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = measured.table.rows[r][c];
        out.summary_json = measured.summary_json;
        out.reached = run.reached();
        out.reason = run.reason;
        return out;
      },
      py::arg("scenario"), py::arg("plan"), py::arg("progress") = nullptr, py::arg("solve_time_cap") = 0.0,
      "The closed loop on a plan from plan(scenario).");
}
