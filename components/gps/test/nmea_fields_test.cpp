#include "components/gps/nmea_fields.hpp"

#include <gtest/gtest.h>

namespace hitch::gps::fields {
namespace {

TEST(NmeaFieldsTest, DecimalAcceptsPlainFixedNotation) {
  double value = 0.0;
  ASSERT_TRUE(decimal("-31.442", value));
  EXPECT_DOUBLE_EQ(value, -31.442);
  ASSERT_TRUE(decimal("+2.5", value));
  EXPECT_DOUBLE_EQ(value, 2.5);
  ASSERT_TRUE(decimal(".5", value));
  EXPECT_DOUBLE_EQ(value, 0.5);
  ASSERT_TRUE(decimal("7.", value));
  EXPECT_DOUBLE_EQ(value, 7.0);
}

TEST(NmeaFieldsTest, DecimalRejectsExponentsInfinityAndJunk) {
  double value = 0.0;
  for (const char* text : {"1e5", "inf", "nan", "-", ".", "1.2.3", " 1", "1 ", "0x10", "--1"}) {
    EXPECT_FALSE(decimal(text, value)) << text;
  }
}

TEST(NmeaFieldsTest, UnsignedDecimalRejectsSign) {
  std::optional<double> value;
  EXPECT_FALSE(optional_unsigned_decimal("-0.9", value));
  ASSERT_TRUE(optional_unsigned_decimal("0.9", value));
  EXPECT_DOUBLE_EQ(*value, 0.9);
}

TEST(NmeaFieldsTest, EmptyFieldsAreAbsentNotZero) {
  std::optional<double> number = 1.0;
  ASSERT_TRUE(optional_decimal("", number));
  EXPECT_FALSE(number.has_value());
  std::optional<UtcTime> time = UtcTime{};
  ASSERT_TRUE(optional_time("", time));
  EXPECT_FALSE(time.has_value());
  std::optional<double> degrees = 1.0;
  ASSERT_TRUE(optional_coordinate("", "", true, degrees));
  EXPECT_FALSE(degrees.has_value());
}

TEST(NmeaFieldsTest, UnsignedHonoursItsMaximum) {
  std::optional<std::uint32_t> value;
  ASSERT_TRUE(optional_unsigned("0133", 4095, value));
  EXPECT_EQ(*value, 133U);
  EXPECT_FALSE(optional_unsigned("4096", 4095, value));
  EXPECT_FALSE(optional_unsigned("12a", 4095, value));
  EXPECT_FALSE(optional_unsigned("99999999999", 4095, value));
}

TEST(NmeaFieldsTest, TimeKeepsFractionDigitsAsNanoseconds) {
  std::optional<UtcTime> time;
  ASSERT_TRUE(optional_time("132819.60", time));
  EXPECT_EQ(*time, (UtcTime{13, 28, 19, 600'000'000}));
  ASSERT_TRUE(optional_time("235960", time));  // leap second
  EXPECT_EQ(time->second, 60);
  ASSERT_TRUE(optional_time("000000.123456789", time));
  EXPECT_EQ(time->nanosecond, 123'456'789U);
}

TEST(NmeaFieldsTest, TimeRejectsOutOfRangeAndMalformed) {
  std::optional<UtcTime> time;
  for (const char* text : {"240000", "126000", "123061", "12345", "1234567", "123456,1", "123456.1234567890", "12a456"}) {
    EXPECT_FALSE(optional_time(text, time)) << text;
  }
}

TEST(NmeaFieldsTest, DateChecksTheCalendar) {
  std::optional<UtcDate> date;
  ASSERT_TRUE(optional_date("180320", date));
  EXPECT_EQ(*date, (UtcDate{2020, 3, 18}));
  ASSERT_TRUE(optional_date("290200", date));  // 2000 is a leap year
  ASSERT_TRUE(optional_date("010199", date));
  EXPECT_EQ(date->year, 1999);
  EXPECT_FALSE(optional_date("290221", date));
  EXPECT_FALSE(optional_date("311120", date));
  EXPECT_FALSE(optional_date("001320", date));
  EXPECT_FALSE(optional_date("18032", date));
}

TEST(NmeaFieldsTest, CoordinateIsDegreesPlusMinutesOverSixty) {
  std::optional<double> degrees;
  ASSERT_TRUE(optional_coordinate("4134.49795459", "N", true, degrees));
  EXPECT_NEAR(*degrees, 41.0 + 34.49795459 / 60.0, 1e-13);
  ASSERT_TRUE(optional_coordinate("09345.03431408", "W", false, degrees));
  EXPECT_NEAR(*degrees, -(93.0 + 45.03431408 / 60.0), 1e-13);
  ASSERT_TRUE(optional_coordinate("0000.0000", "S", true, degrees));
  EXPECT_EQ(*degrees, 0.0);
  ASSERT_TRUE(optional_coordinate("9000", "N", true, degrees));
  EXPECT_EQ(*degrees, 90.0);
}

TEST(NmeaFieldsTest, CoordinateRejectsBadMinutesDegreesAndHemispheres) {
  std::optional<double> degrees;
  EXPECT_FALSE(optional_coordinate("4160.0", "N", true, degrees));    // 60 minutes
  EXPECT_FALSE(optional_coordinate("9100.0", "N", true, degrees));    // beyond the pole
  EXPECT_FALSE(optional_coordinate("18100.0", "E", false, degrees));  // beyond the antimeridian
  EXPECT_FALSE(optional_coordinate("4134.5", "E", true, degrees));    // longitude hemisphere on a latitude
  EXPECT_FALSE(optional_coordinate("434.5", "N", true, degrees));     // ambiguous degree digits
  EXPECT_FALSE(optional_coordinate("4134.5", "", true, degrees));     // hemisphere missing
  EXPECT_FALSE(optional_coordinate("", "N", true, degrees));          // value missing
  EXPECT_FALSE(optional_coordinate("41-4.5", "N", true, degrees));
  EXPECT_FALSE(optional_coordinate("4134.5e1", "N", true, degrees));
}

}  // namespace
}  // namespace hitch::gps::fields
