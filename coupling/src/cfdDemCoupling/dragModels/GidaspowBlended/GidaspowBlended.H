/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::GidaspowBlended

Description
    Gidaspow drag with the continuous Ergun / Wen-Yu blend of MFIX-Exa's
    Gidaspow law (the drag of the report's simulations, chapter 2):

      phi = arctan(262.5 (eps - 0.8))/pi + 0.5
      beta = (1 - phi) beta_Ergun + phi beta_WenYu

    (262.5 = 150 x 1.75; forms in Gidaspow.H). phi is 0.5 at eps = 0.8,
    0.012 at 0.7 and 0.994 at 1, so K_p is smooth across the switch. The
    drag law of the cases: `dragModel GidaspowBlended;`.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_GidaspowBlended_H
#define cfdDem_GidaspowBlended_H

#include "Gidaspow.H"

namespace Foam
{
namespace cfdDem
{

class GidaspowBlended
:
    public Gidaspow
{
protected:

        virtual scalar wenYuWeight(scalar eps) const;


public:

    TypeName("GidaspowBlended");

    static constexpr scalar blendSlope = 262.5;

    GidaspowBlended(const dictionary& couplingDict, scalar rhoGas, scalar muGas);
};


} // End namespace cfdDem
} // End namespace Foam

#endif
