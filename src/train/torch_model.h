// The Perceiver predictor as libtorch tensors: the same math as predictor/perceiver.h, batched over words.
// Internal to gesture_train (torch_*.cc only include it). Parameters are kept under their state_dict names, so
// import from and export to predictor::PerceiverWeights is a copy per tensor in ForEachTensor order.
#pragma once

#include <torch/torch.h>

#include <string>
#include <unordered_map>
#include <vector>

#include "predictor/perceiver.h"

namespace gesture::train {

class TorchPerceiver {
 public:
  TorchPerceiver(const predictor::ArchitectureConfig& arch, const predictor::PerceiverWeights& init);

  // inputs [B x M] -> (placement logits [B], intensity logits [B]).
  std::pair<torch::Tensor, torch::Tensor> Forward(const torch::Tensor& inputs) const;

  std::vector<torch::Tensor> parameters() const { return parameters_; }
  predictor::PerceiverWeights ExportWeights() const;
  // Copies of every parameter (for keeping the best epoch) and restoring them.
  std::vector<torch::Tensor> Snapshot() const;
  void Restore(const std::vector<torch::Tensor>& snapshot);

 private:
  const torch::Tensor& P(const std::string& name) const { return by_name_.at(name); }
  torch::Tensor LayerNorm(const torch::Tensor& x, const std::string& name) const;
  torch::Tensor Linear(const torch::Tensor& x, const std::string& name) const;
  torch::Tensor Ffn(const torch::Tensor& z, const std::string& name) const;
  torch::Tensor Attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v, int heads) const;

  predictor::ArchitectureConfig arch_;
  torch::Tensor positions_;  // [M x (2K+1)] constant
  std::vector<std::string> names_;
  std::vector<torch::Tensor> parameters_;
  std::unordered_map<std::string, torch::Tensor> by_name_;
};

}  // namespace gesture::train
