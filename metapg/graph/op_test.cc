#include "metapg/graph/op.h"

#include <gtest/gtest.h>

#include <set>

namespace metapg {
namespace {

const ValueType kScalar = ValueType::Tensor(Shape::kScalar);
const ValueType kBatch = ValueType::Tensor(Shape::kBatch);
const ValueType kAction = ValueType::Tensor(Shape::kBatchAction);
const ValueType kState = ValueType::Tensor(Shape::kBatchState);

std::optional<ValueType> TypeOf(Op op, std::vector<ValueType> operands) {
  return CheckTypes(op, operands).type;
}

TEST(OpTest, NamesAreUniqueAndRoundTrip) {
  std::set<std::string_view> names;
  for (const OpInfo& info : AllOps()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(OpFromName(info.name), info.op);
    EXPECT_FALSE(info.doc.empty()) << info.name;
  }
  EXPECT_FALSE(OpFromName("no_such_op").has_value());
}

TEST(OpTest, InputsComeFirstInTheirFixedOrder) {
  for (int i = 0; i < kNumInputs; ++i) EXPECT_EQ(Info(static_cast<Op>(i)).role, OpRole::kInput);
  EXPECT_EQ(Info(Op::kPolicy).input_type, ValueType::PolicyNetwork());
  EXPECT_EQ(Info(Op::kReward).input_type, kBatch);
  EXPECT_EQ(Info(Op::kDiscount).input_type, kScalar);
}

TEST(OpTest, ElementwiseOpsBroadcastAsThePaperSays) {
  EXPECT_EQ(TypeOf(Op::kAdd2, {kBatch, kScalar}), kBatch);
  EXPECT_EQ(TypeOf(Op::kMul2, {kScalar, kScalar}), kScalar);
  EXPECT_EQ(TypeOf(Op::kSub, {kBatch, kAction}), kAction);
  EXPECT_EQ(TypeOf(Op::kAdd3, {kState, kBatch, kScalar}), kState);
  EXPECT_FALSE(TypeOf(Op::kAdd2, {kAction, kState}).has_value());
}

TEST(OpTest, NetworksAndDistributionsAreNotTensors) {
  EXPECT_FALSE(TypeOf(Op::kAdd2, {ValueType::CriticNetwork(), kBatch}).has_value());
  EXPECT_FALSE(TypeOf(Op::kExp, {ValueType::Distribution()}).has_value());
  EXPECT_FALSE(TypeOf(Op::kMeanAll, {ValueType::PolicyNetwork()}).has_value());
  EXPECT_EQ(TypeOf(Op::kSample, {ValueType::Distribution()}), kAction);
  EXPECT_FALSE(TypeOf(Op::kSample, {kAction}).has_value());
}

TEST(OpTest, NetworkOpsCheckTheirOperands) {
  EXPECT_EQ(TypeOf(Op::kActionDist, {ValueType::PolicyNetwork(), kState}),
            ValueType::Distribution());
  EXPECT_FALSE(TypeOf(Op::kActionDist, {ValueType::CriticNetwork(), kState}).has_value());
  EXPECT_FALSE(TypeOf(Op::kActionDist, {ValueType::PolicyNetwork(), kAction}).has_value());
  EXPECT_EQ(TypeOf(Op::kQValue, {ValueType::CriticNetwork(), kState, kAction}), kBatch);
  EXPECT_FALSE(TypeOf(Op::kQValue, {ValueType::CriticNetwork(), kAction, kState}).has_value());
  EXPECT_EQ(TypeOf(Op::kLogProb, {ValueType::Distribution(), kAction}), kBatch);
}

TEST(OpTest, ArrayOnlyAndScalarOnlySlotsRejectTheOther) {
  EXPECT_FALSE(TypeOf(Op::kMeanAll, {kScalar}).has_value());
  EXPECT_FALSE(TypeOf(Op::kCumsum, {kScalar}).has_value());
  EXPECT_EQ(TypeOf(Op::kMeanLast, {kAction}), kBatch);
  EXPECT_EQ(TypeOf(Op::kMeanLast, {kBatch}), kScalar);
  EXPECT_EQ(TypeOf(Op::kDiscountedCumsum, {kBatch, kScalar}), kBatch);
  EXPECT_FALSE(TypeOf(Op::kDiscountedCumsum, {kBatch, kBatch}).has_value());
  EXPECT_EQ(TypeOf(Op::kPolicyLoss, {kScalar}), kScalar);
  EXPECT_FALSE(TypeOf(Op::kPolicyLoss, {kBatch}).has_value());
}

TEST(OpTest, ErrorsSayWhichOperandAndWhatWasExpected) {
  TypeCheck check = CheckTypes(Op::kQValue, std::vector{kBatch, kState, kAction});
  EXPECT_FALSE(check.type);
  EXPECT_NE(check.error.find("operand 0"), std::string::npos) << check.error;
  EXPECT_NE(check.error.find("critic network"), std::string::npos) << check.error;
  check = CheckTypes(Op::kAdd2, std::vector{kBatch});
  EXPECT_NE(check.error.find("takes 2 operands"), std::string::npos) << check.error;
}

}  // namespace
}  // namespace metapg
