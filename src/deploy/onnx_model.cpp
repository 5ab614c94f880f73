// Building the policy and abort-test graphs with ONNX's own protobuf classes,
// and reading a network's initializers back.
#include "lnt/deploy/onnx_model.hpp"

#include <onnx/onnx_pb.h>

#include <cstring>
#include <fstream>
#include <initializer_list>
#include <vector>

#include "lnt/core/error.hpp"

namespace lnt {

namespace {

// One graph under construction, with unique names for its intermediate values.
class GraphBuilder {
 public:
  explicit GraphBuilder(onnx::GraphProto& graph) : graph_(graph) {}

  std::string floats(const std::string& name, const std::vector<int64_t>& dims, const float* data) {
    onnx::TensorProto* t = graph_.add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    int64_t count = 1;
    for (int64_t d : dims) {
      t->add_dims(d);
      count *= d;
    }
    t->set_raw_data(std::string(reinterpret_cast<const char*>(data), static_cast<size_t>(count) * sizeof(float)));
    return name;
  }
  std::string floats(const std::string& name, const std::vector<float>& values) {
    return floats(name, {static_cast<int64_t>(values.size())}, values.data());
  }
  std::string scalar(const std::string& name, float value) { return floats(name, {}, &value); }
  std::string integers(const std::string& name, const std::vector<int64_t>& values) {
    onnx::TensorProto* t = graph_.add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::INT64);
    t->add_dims(static_cast<int64_t>(values.size()));
    for (int64_t v : values) t->add_int64_data(v);
    return name;
  }

  // A node of `op` on `inputs`; returns the name of its (first) output, `out` if given.
  std::string node(const std::string& op, std::initializer_list<std::string> inputs, const std::string& out = "") {
    onnx::NodeProto* n = graph_.add_node();
    n->set_op_type(op);
    n->set_name(op + "_" + std::to_string(graph_.node_size()));
    for (const auto& i : inputs) n->add_input(i);
    const std::string name = out.empty() ? "t" + std::to_string(graph_.node_size()) : out;
    n->add_output(name);
    last_ = n;
    return name;
  }
  // Attributes of the node made last.
  void attribute(const std::string& name, int64_t value) {
    onnx::AttributeProto* a = last_->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(value);
  }
  void attribute(const std::string& name, const std::vector<int64_t>& values) {
    onnx::AttributeProto* a = last_->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t v : values) a->add_ints(v);
  }

  // A graph input or output of element type `type` and shape `dims` (-1: the batch, "N").
  void value(bool input, const std::string& name, int type, const std::vector<int64_t>& dims) {
    onnx::ValueInfoProto* v = input ? graph_.add_input() : graph_.add_output();
    v->set_name(name);
    onnx::TypeProto_Tensor* t = v->mutable_type()->mutable_tensor_type();
    t->set_elem_type(type);
    onnx::TensorShapeProto* shape = t->mutable_shape();
    for (int64_t d : dims) {
      if (d < 0)
        shape->add_dim()->set_dim_param("N");
      else
        shape->add_dim()->set_dim_value(d);
    }
  }

  // The K members of `net` on x ([1, N, in] or [K, N, in]): [K, N, out].
  std::string ensemble(const DenseEnsemble& net, std::string x) {
    for (int64_t l = 0; l < net.layers(); ++l) {
      const int64_t in = net.widths[static_cast<size_t>(l)], out = net.widths[static_cast<size_t>(l) + 1];
      const std::string layer = "dense" + std::to_string(l);
      const auto w = floats(layer + ".weight", {net.members, in, out}, net.weights[static_cast<size_t>(l)].data());
      const auto b = floats(layer + ".bias", {net.members, 1, out}, net.biases[static_cast<size_t>(l)].data());
      x = node("Add", {node("MatMul", {x, w}), b});
      if (l + 1 < net.layers()) x = node("Relu", {x});
    }
    return x;
  }

 private:
  onnx::GraphProto& graph_;
  onnx::NodeProto* last_ = nullptr;
};

onnx::ModelProto new_model(const std::string& graph_name, const std::string& description) {
  onnx::ModelProto model;
  model.set_ir_version(kOnnxIrVersion);  // opset 17's, whatever the libonnx at hand writes by default
  model.set_producer_name("lnt");
  model.set_doc_string(description);
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOnnxOpset);
  model.mutable_graph()->set_name(graph_name);
  return model;
}

void write_model(const onnx::ModelProto& model, const std::string& path) {
  std::string bytes;
  if (!model.SerializeToString(&bytes)) throw IoError("cannot encode the ONNX model for '" + path + "'");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw IoError("cannot write '" + path + "'");
}

}  // namespace

void write_policy_model(const AgentNetworks& n, const std::string& path, const std::string& description) {
  n.check();
  if (n.policy.weights.empty()) throw std::invalid_argument("write_policy_model: there is no policy network");
  onnx::ModelProto model = new_model("policy", description);
  GraphBuilder g(*model.mutable_graph());
  const int64_t obs = n.observation_space.flat_size();
  g.value(true, "observation", onnx::TensorProto::FLOAT, {-1, obs});
  const std::string x = g.node("Unsqueeze", {"observation", g.integers("axis0", {0})});  // [1, N, obs]
  const std::string out = g.ensemble(n.policy, x);                                       // [K, N, outputs]
  if (n.action_space.is_discrete()) {
    const std::string mean = g.node("ReduceMean", {out});
    g.attribute("axes", std::vector<int64_t>{0});
    g.attribute("keepdims", int64_t{0});
    g.node("ArgMax", {mean}, "action");  // the first of the highest, as lnt acts
    g.attribute("axis", int64_t{1});
    g.attribute("keepdims", int64_t{0});
    g.value(false, "action", onnx::TensorProto::INT64, {-1});
  } else {
    const std::string unit = g.node("Tanh", {g.node("Squeeze", {out, "axis0"})});  // [N, A]
    const std::string shifted = g.node("Add", {unit, g.scalar("one", 1.0f)});
    g.node("Add",
           {g.node("Mul", {shifted, g.floats("action_scale", box_action_scale(n.action_space))}),
            g.floats("action_low", n.action_space.low)},
           "action");
    g.value(false, "action", onnx::TensorProto::FLOAT, {-1, n.action_space.flat_size()});
  }
  write_model(model, path);
}

void write_abort_model(const AgentNetworks& n, AbortRule rule, double q_min, const std::string& path,
                       const std::string& description) {
  n.check();
  if (n.critics.weights.empty()) throw std::invalid_argument("write_abort_model: there are no critic networks");
  onnx::ModelProto model = new_model("abort_test", description);
  GraphBuilder g(*model.mutable_graph());
  const int64_t obs = n.observation_space.flat_size(), k = n.critics.members;
  g.value(true, "observation", onnx::TensorProto::FLOAT, {-1, obs});
  const std::string axis0 = g.integers("axis0", {0});
  std::string values;  // [K, N]
  if (n.action_space.is_discrete()) {
    g.value(true, "action", onnx::TensorProto::INT64, {-1});
    const std::string all = g.ensemble(n.critics, g.node("Unsqueeze", {"observation", axis0}));  // [K, N, A]
    const std::string chosen = g.node("OneHot", {"action", g.integers("depth", {n.action_space.n}),
                                                 g.floats("off_on", std::vector<float>{0.0f, 1.0f})});
    g.attribute("axis", int64_t{-1});
    values = g.node("ReduceSum", {g.node("Mul", {all, chosen}), g.integers("axis2", {2})});
    g.attribute("keepdims", int64_t{0});
  } else {
    g.value(true, "action", onnx::TensorProto::FLOAT, {-1, n.action_space.flat_size()});
    // the critics read the action scaled to [-1, 1], clamped
    const std::string scaled = g.node("Div", {g.node("Sub", {"action", g.floats("action_low", n.action_space.low)}),
                                              g.floats("action_scale", box_action_scale(n.action_space))});
    const std::string unit =
        g.node("Clip", {g.node("Sub", {scaled, g.scalar("one", 1.0f)}), g.scalar("minus_one", -1.0f), "one"});
    const std::string x = g.node("Concat", {"observation", unit});
    g.attribute("axis", int64_t{1});
    const std::string out = g.ensemble(n.critics, g.node("Unsqueeze", {x, axis0}));  // [K, N, 1]
    values = g.node("Squeeze", {out, g.integers("axis2", {2})});
  }
  g.node("Transpose", {values}, "q_values");
  g.attribute("perm", std::vector<int64_t>{1, 0});
  g.value(false, "q_values", onnx::TensorProto::FLOAT, {-1, k});
  // optimistic: all K below Q_min (the largest is); pessimistic: any (the smallest); realistic: the mean
  const char* reduce = rule == AbortRule::optimistic    ? "ReduceMax"
                       : rule == AbortRule::pessimistic ? "ReduceMin"
                                                        : "ReduceMean";
  const std::string vote = g.node(reduce, {"q_values"});
  g.attribute("axes", std::vector<int64_t>{1});
  g.attribute("keepdims", int64_t{0});
  const std::string threshold = g.scalar("q_min_value", static_cast<float>(q_min));
  g.node("Less", {vote, threshold}, "abort");
  g.value(false, "abort", onnx::TensorProto::BOOL, {-1});
  g.node("Identity", {threshold}, "q_min");
  g.value(false, "q_min", onnx::TensorProto::FLOAT, {});
  write_model(model, path);
}

namespace {

std::vector<float> tensor_floats(const onnx::TensorProto& t, const std::string& path) {
  int64_t count = 1;
  for (int64_t d : t.dims()) count *= d;
  std::vector<float> out(static_cast<size_t>(count));
  if (t.data_type() != onnx::TensorProto::FLOAT)
    throw UserError("'" + path + "': initializer '" + t.name() + "' is not a float tensor");
  if (t.has_raw_data() && t.raw_data().size() == out.size() * sizeof(float))
    std::memcpy(out.data(), t.raw_data().data(), t.raw_data().size());
  else if (t.float_data_size() == count)
    std::copy(t.float_data().begin(), t.float_data().end(), out.begin());
  else
    throw UserError("'" + path + "': initializer '" + t.name() + "' holds the wrong number of values");
  return out;
}

}  // namespace

DenseEnsemble read_model_network(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError("cannot read '" + path + "'");
  onnx::ModelProto model;
  if (!model.ParseFromIstream(&in)) throw UserError("'" + path + "' is not an ONNX model");
  DenseEnsemble net;
  for (int64_t l = 0;; ++l) {
    const std::string layer = "dense" + std::to_string(l);
    const onnx::TensorProto *w = nullptr, *b = nullptr;
    for (const auto& t : model.graph().initializer()) {
      if (t.name() == layer + ".weight") w = &t;
      if (t.name() == layer + ".bias") b = &t;
    }
    if (!w || !b) break;
    if (w->dims_size() != 3) throw UserError("'" + path + "': " + layer + ".weight is not [K, in, out]");
    if (l == 0) {
      net.members = w->dims(0);
      net.widths.push_back(w->dims(1));
    }
    net.widths.push_back(w->dims(2));
    net.weights.push_back(tensor_floats(*w, path));
    net.biases.push_back(tensor_floats(*b, path));
  }
  if (net.weights.empty()) throw UserError("'" + path + "' holds no network lnt exported (no dense0.weight)");
  try {
    net.check();
  } catch (const std::invalid_argument& e) {
    throw UserError("'" + path + "': " + e.what());
  }
  return net;
}

}  // namespace lnt
