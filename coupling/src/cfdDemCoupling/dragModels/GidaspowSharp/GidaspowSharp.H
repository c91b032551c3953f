/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::GidaspowSharp

Description
    Gidaspow (1994) drag as the textbook states it: Ergun below eps = 0.8,
    Wen & Yu at and above it (phi = 0 or 1; forms in Gidaspow.H). K_p jumps
    at the switch (by a factor 0.35-0.79 at bubble edges). Selected by
    `dragModel GidaspowSharp;`; the cases use GidaspowBlended.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_GidaspowSharp_H
#define cfdDem_GidaspowSharp_H

#include "Gidaspow.H"

namespace Foam
{
namespace cfdDem
{

class GidaspowSharp
:
    public Gidaspow
{
protected:

        virtual scalar wenYuWeight(scalar eps) const
        {
            return eps < epsSwitch ? 0 : 1;
        }


public:

    TypeName("GidaspowSharp");

    GidaspowSharp(const dictionary& couplingDict, scalar rhoGas, scalar muGas);
};


} // End namespace cfdDem
} // End namespace Foam

#endif
