#pragma once
// The genome of a BestIndividual text proto among the data files (examples/<paper>/genomes/...), for
// tests that pin an evolved gait.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <google/protobuf/text_format.h>

#include "proto/evo.pb.h"
#include "sim/data_files.hpp"

namespace evo::sim {

inline proto::Genome genome_file(const std::string& name) {
  std::ifstream in(find_data_file(name, "genome file"));
  std::stringstream text;
  text << in.rdbuf();
  proto::BestIndividual best;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text.str(), &best)) << name;
  return best.genome();
}

}  // namespace evo::sim
