/* Negative control of the float poison: this file must NOT compile under cmake/sat_no_float.h. */
double sat_check_uses_double(void);
double sat_check_uses_double(void)
{
    return 0.5;
}
