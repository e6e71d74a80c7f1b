//! vdyn-gen: the compiler. YAML model -> validated [`vdyn_runtime::model::Model`] ->
//! kinematic tree (petgraph) -> sparsity analysis -> emitters.
