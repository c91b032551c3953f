/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::Gunn

Description
    Gunn (1978), Int. J. Heat Mass Transfer 21, 467-476, eq. (11):

        Nu = (7 - 10 eps + 5 eps^2)(1 + 0.7 Re^0.2 Pr^(1/3))
           + (1.33 - 2.4 eps + 1.2 eps^2) Re^0.7 Pr^(1/3)

    valid for 0.35 <= eps <= 1 and Re up to 1e5 (Gunn 1978, Int. J. Heat Mass Transfer 21:467). No
    coefficients (a GunnCoeffs dictionary is an error).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_Gunn_H
#define cfdDem_Gunn_H

#include "heatTransferModel.H"

namespace Foam
{
namespace cfdDem
{

class Gunn : public heatTransferModel
{
public:

    TypeName("Gunn");

    explicit Gunn(const dictionary& thermalDict);

    scalar Nu(scalar eps, scalar Re, scalar Pr) const override;
};

} // End namespace cfdDem
} // End namespace Foam

#endif
