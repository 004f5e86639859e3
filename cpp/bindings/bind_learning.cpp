// Bindings of the kernel learner's parts: its random generator, its state features and its parameters.
#include "arguments.hpp"

#include <pybind11/stl.h>

#include "mersenne_random.hpp"
#include "random.hpp"
#include "state_features.hpp"
#include "tabular_learner.hpp"

namespace ei_bind {
namespace {

// A seeded generator with random() and randrange(n); `index_bits` > 0 bounds n below 2^index_bits.
template <class Generator>
void bind_generator(py::module_& m, const char* name, int index_bits) {
  py::class_<Generator>(m, name)
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def("random", [](Generator& r) { return r.uniform(); })
      .def(
          "randrange",
          [index_bits](Generator& r, std::int64_t n) {
            if (n <= 0) bad("empty range for randrange(" + std::to_string(n) + ")");
            if (index_bits > 0 && n >= (std::int64_t{1} << index_bits)) {
              bad("randrange(" + std::to_string(n) + ") needs n < 2**" + std::to_string(index_bits));
            }
            return static_cast<std::int64_t>(r.index(static_cast<std::uint64_t>(n)));
          },
          py::arg("n"));
}

}  // namespace

void bind_learning(py::module_& m) {
  m.attr("FEATURE_POSITION") = static_cast<int>(ei::FeatureKind::kPosition);
  m.attr("FEATURE_HEADING") = static_cast<int>(ei::FeatureKind::kHeading);
  m.attr("FEATURE_TASK") = static_cast<int>(ei::FeatureKind::kTask);

  bind_generator<ei::Random>(m, "Random", 0);
  // CPython's random.Random stream, for the tests that hold the kernel to it.
  bind_generator<ei::MersenneRandom>(m, "MersenneRandom", 32);

  py::class_<ei::StateFeature>(m, "StateFeature")
      .def_static("position", &ei::StateFeature::position, py::arg("x_cells"), py::arg("y_cells"), py::arg("width"),
                  py::arg("height"))
      .def_static("heading", &ei::StateFeature::heading, py::arg("bins"))
      .def_static("task", &ei::StateFeature::task, py::arg("values"))
      .def_property_readonly("kind", [](const ei::StateFeature& f) { return static_cast<int>(f.kind); })
      .def_property_readonly("size", &ei::StateFeature::size)
      .def(
          "value",
          [](const ei::StateFeature& f, double x, double y, double heading, int task) {
            return f.value({x, y}, heading, task);
          },
          py::arg("x"), py::arg("y"), py::arg("heading"), py::arg("task"));

  py::class_<ei::LearnerParams> learner_params(m, "LearnerParams");
  learner_params
      .def(py::init([](double rho, double epsilon, double gamma, bool multistate, std::vector<int> classes,
                       bool mersenne) {
             return ei::LearnerParams{rho, epsilon, gamma, multistate, std::move(classes), mersenne};
           }),
           py::arg("rho") = ei::LearnerParams{}.rho, py::arg("epsilon") = ei::LearnerParams{}.epsilon,
           py::arg("gamma") = ei::LearnerParams{}.gamma, py::arg("multistate") = ei::LearnerParams{}.multistate,
           py::arg("classes") = std::vector<int>{}, py::arg("mersenne") = false);
  using L = ei::LearnerParams;
  readwrite_fields(learner_params, EI_FIELD(L, rho), EI_FIELD(L, epsilon), EI_FIELD(L, gamma),
      EI_FIELD(L, multistate), EI_FIELD(L, classes), EI_FIELD(L, mersenne));
  learner_params.def("__repr__", [](const ei::LearnerParams& p) {
    // The hierarchical fields only when set, so a flat learner's repr stays short.
    std::vector<std::pair<const char*, py::object>> fields{{"rho", py::float_(p.rho)},
                                                           {"epsilon", py::float_(p.epsilon)},
                                                           {"gamma", py::float_(p.gamma)},
                                                           {"multistate", py::bool_(p.multistate)}};
    if (!p.classes.empty()) fields.emplace_back("classes", py::cast(p.classes));
    if (p.mersenne) fields.emplace_back("mersenne", py::bool_(true));
    return fields_repr("LearnerParams", fields);
  });
}

}  // namespace ei_bind
