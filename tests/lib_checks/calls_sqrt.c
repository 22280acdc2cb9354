/* Negative control of check_symbols.sh: an object that needs libm's sqrt. */
double sqrt(double);
double sat_check_calls_sqrt(double x);
double sat_check_calls_sqrt(double x)
{
    return sqrt(x);
}
