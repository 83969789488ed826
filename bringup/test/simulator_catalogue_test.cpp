// The simulator's catalogue: WriteSimulatorCatalogue writes what robots read back.
#include "simulator_catalogue.h"

#include <gtest/gtest.h>

#include "rendezvous/interfaces/errors.h"
#include "rendezvous/interfaces/params.h"
#include "rendezvous/test_support/temp_dir.h"

namespace rendezvous::cli {
namespace {

void ExpectSameClasses(const objects::ObjectCatalogue& got, const objects::ObjectCatalogue& want) {
  ASSERT_EQ(got.classes.size(), want.classes.size());
  for (size_t i = 0; i < want.classes.size(); ++i) {
    const auto& g = got.classes[i];
    const auto& w = want.classes[i];
    EXPECT_EQ(g.name, w.name) << i;
    EXPECT_LT((g.extent - w.extent).norm(), 1e-12) << w.name;
    EXPECT_EQ(g.yaw_symmetry_order, w.yaw_symmetry_order) << w.name;
    ASSERT_EQ(g.model_points.size(), w.model_points.size()) << w.name;
    for (size_t k = 0; k < w.model_points.size(); ++k) {
      ASSERT_LT((g.model_points[k] - w.model_points[k]).norm(), 1e-6f) << w.name << " point " << k;
    }
  }
}

TEST(SimulatorCatalogue, ClassesAndSymmetriesAreTheWorlds) {
  const simulator::ObjectWorldParams params;
  const objects::ObjectCatalogue catalogue = SimulatorCatalogue(params);
  ASSERT_EQ(catalogue.classes.size(), params.classes.size());
  for (size_t i = 0; i < params.classes.size(); ++i) {
    EXPECT_EQ(catalogue.classes[i].name, params.classes[i].name);
  }
  const int bin = catalogue.Find("bin");
  ASSERT_GE(bin, 0);
  EXPECT_EQ(catalogue.classes[bin].yaw_symmetry_order, 0);  // a cylinder
}

class WriteSimulatorCatalogueTest : public TempDirTest {};

TEST_F(WriteSimulatorCatalogueTest, BuiltinCatalogueRoundTrips) {
  WriteSimulatorCatalogue({}, Path("builtin"));
  ExpectSameClasses(objects::ReadCatalogue(Path("builtin")), SimulatorCatalogue({}));
}

TEST_F(WriteSimulatorCatalogueTest, ExperimentClassesRoundTrip) {
  const ParamNode simulator = ParamNode::Parse(
      "simulator:\n  model_points: 120\n  classes:\n    - name: box\n"
      "    - {name: crate, shape: box, size_x: 0.4, size_y: 0.3, size_z: 0.2}\n",
      "exp.yaml");
  const auto params = simulator::ObjectWorldParams::FromParams(simulator.Section("simulator"));
  WriteSimulatorCatalogue(params, Path("run/catalogue"));
  const objects::ObjectCatalogue back = objects::ReadCatalogue(Path("run/catalogue"));
  ExpectSameClasses(back, SimulatorCatalogue(params));
  ASSERT_EQ(back.classes.size(), 2u);
  EXPECT_EQ(back.classes[1].name, "crate");
  EXPECT_LT((back.classes[1].extent - Eigen::Vector3d(0.4, 0.3, 0.2)).norm(), 1e-12);
}

TEST_F(WriteSimulatorCatalogueTest, InvalidWorldIsRefused) {
  simulator::ObjectWorldParams params;
  params.classes[0].name = params.classes[1].name;
  EXPECT_THROW(WriteSimulatorCatalogue(params, Path("bad")), ConfigError);
}

}  // namespace
}  // namespace rendezvous::cli
