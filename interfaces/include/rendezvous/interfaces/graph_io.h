// Readers and writers of pose graphs: g2o 2D/3D files, per-robot g2o folders, Kimera-Multi csv.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "rendezvous/interfaces/pose_graph.h"

namespace rendezvous {

/// How integer vertex ids of a g2o file map to keys.
enum class G2oKeyFormat {
  kAuto,         ///< GTSAM symbols when an id has a non-zero top byte, plain ids otherwise
  kPlain,        ///< id -> Key::Pose(default_robot, id)
  kGtsamSymbol,  ///< robot character in the top 8 bits ('a' = robot 0), index in the low 56
};

struct G2oReadOptions {
  G2oKeyFormat key_format = G2oKeyFormat::kAuto;
  uint32_t default_robot = 0;  ///< robot of plain ids
};

/// Reads a g2o file with VERTEX_SE3:QUAT / EDGE_SE3:QUAT (21 upper-triangular information
/// entries, order x y z rx ry rz) and VERTEX_SE2 / EDGE_SE2 (6 entries, order x y theta; lifted
/// to 3D with rotations about z). Files without VERTEX lines are fine (variables are created
/// from the edges, without estimates); repeated edges are all kept; blank lines and '#' comments
/// are skipped. Throws ParseError naming file, line and reason for: malformed or short lines,
/// unknown tags, NaN/inf, quaternions far from unit norm (|1 - |q|| > 1e-3), information
/// matrices whose translation or rotation block is not positive definite, duplicate vertex ids,
/// and edges to missing vertices of robots that have vertices in the file. A translation-rotation
/// coupling that makes the whole information indefinite (cubicle.g2o) is dropped. Throws IoError
/// if the file cannot be opened.
PoseGraph ReadG2o(const std::string& path, const G2oReadOptions& options = {});
/// As above, from a stream; `source` names it in messages.
PoseGraph ReadG2o(std::istream& in, const std::string& source, const G2oReadOptions& options = {});
/// As above, from the file's text.
PoseGraph ReadG2oText(const std::string& text, const std::string& source,
                      const G2oReadOptions& options = {});

/// Writes VERTEX/EDGE lines (2D tags when the graph is planar). Variables without an estimate
/// are written at the identity. kAuto writes plain ids for a robot-0 graph, symbols otherwise.
/// With `vertices_of_robot` >= 0 only that robot's vertices are written (distributed-mapper's
/// per-robot layout, whose edges may name other robots' keys).
/// Throws IoError, or ValueError when keys collide in `key_format`.
void WriteG2o(const PoseGraph& graph, const std::string& path,
              G2oKeyFormat key_format = G2oKeyFormat::kPlain, int vertices_of_robot = -1);

/// Reads a folder of per-robot g2o files (distributed-mapper layout: 0.g2o, 1.g2o, ...;
/// GTSAM symbol keys). An inter-robot edge present in both robots' files is kept once.
/// `fullGraph.g2o` is ignored. Throws IoError when the folder has no per-robot files.
PoseGraph ReadG2oFolder(const std::string& dir);

/// Reads a Kimera-Multi / dpgo_ros folder: robotK/measurements.csv with columns
/// robot_src,pose_src,robot_dst,pose_dst,qx,qy,qz,qw,tx,ty,tz,kappa,tau,is_known_inlier,weight.
/// Information is set so that the isotropic weights are exactly kappa and tau
/// (Omega_t = tau I, Omega_R = 2 kappa I). Inter-robot rows present twice are kept once.
/// Variables have no estimates.
PoseGraph ReadKimeraMultiFolder(const std::string& dir);
/// One robot's measurements.csv of that layout (header line first), its factors in file order;
/// `source` names the stream in messages. Throws ParseError naming source, line and column.
std::vector<RelativePoseFactor> ReadKimeraMeasurements(std::istream& in, const std::string& source);

/// Dispatches on what `path` is: a g2o file, a folder of per-robot g2o files, or a Kimera-Multi
/// folder. Throws IoError for anything else, ParseError for a graph without any variable (an
/// empty file is an error, not a run of 0 poses).
PoseGraph LoadGraph(const std::string& path);

/// Re-assigns the variables of a single-robot graph to `num_robots` contiguous blocks in the
/// order of their original index (block k = robot k); indices are kept. Throws
/// ValueError when num_robots is 0 or exceeds the number of variables.
PoseGraph SplitIntoRobots(const PoseGraph& graph, uint32_t num_robots);

}  // namespace rendezvous
