// The pipeline's methods and the k-NN back-ends by name. Names are resolved
// to these enums once, where options are read (the CLI, the studio's
// scripts, a database's metadata); the per-frame path compares enums. The
// names are those of the CLI options, the JSON outputs and the database
// metadata: to_string() gives them back.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace troupe::perf {

// How the pipeline turns the k-NN query into a pose (pipeline.h): one of
// the online local models of local_model.h fitted per frame, the global
// linear map (global_linear.h), or the calibration pose pinned by IK only.
enum class Method { kcca, knn_blend, local_pca, local_linear, global_linear, ik };

std::string_view to_string(Method method);
// Throws base::Error "unknown method 'x' (expected one of ik, knn_blend, ...)".
Method parse_method(std::string_view name);
// Every method in the evaluation's order: ik, knn_blend, local_pca,
// local_linear, global_linear, kcca.
const std::vector<Method>& all_methods();
std::vector<std::string> method_names();  // the same as names
// Whether the method fits a local model of local_model.h on the neighbours
// (kcca, knn_blend, local_pca, local_linear).
bool is_local_model(Method method);

// The k-NN back-ends of knn_index.h. Their one table (names, factories,
// listing order: knn_index_names()) is in knn_index.cpp.
enum class KnnBackend { scan, nanoflann, pca_kdtree, hnsw, ann };

std::string_view to_string(KnnBackend backend);  // "scan", "nanoflann", "pca-kdtree", "hnsw", "ann"
// Throws base::Error "unknown k-NN index 'x' (valid: scan, nanoflann, ...)".
KnnBackend parse_knn_backend(std::string_view name);

}  // namespace troupe::perf
